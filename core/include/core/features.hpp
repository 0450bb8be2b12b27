#pragma once
// Grading features (SPEC §7 "Features"; paper II-B): for each non-root joint i with parent j,
// J_i = (P_Vi - P_Vj) / ||P_Vi - P_Vj||, a unit vector independent of the person's size.
//
// The product's features (SPEC §7.1) differ in two ways:
//  - the pelvis: the two HipCenter->Hip limbs are about 11 cm long, so a centimetre of joint
//    jitter turns them by several degrees; and they carry one piece of information, the pelvis's
//    orientation. The HipLeft feature is therefore the pelvis direction HipLeft->HipRight
//    (about 22 cm, twice as steady), and the HipRight feature is the same vector with weight 0
//    (graded once; its limb shows the pelvis's score);
//  - a confidence per feature from the tracking states of both ends (the lower of the two):
//    Tracked 1, Inferred kInferredWeight, NotTracked 0. A feature without confidence keeps its
//    previous direction: a stale joint keeps its direction relative to its parent, instead of
//    an old absolute position that breaks the limb when the parent moves;
//  - given the person's limb lengths (calibrated, or measured in a still window), a limb whose
//    length disagrees loses confidence: full within kLengthTolerance, none beyond
//    kLengthRejection, linear between. The SDK reports some occluded joints as Tracked but snapped
//    onto the body part in front (SPEC §6's premise); their limbs come out far too short or long.
//    The voted skeleton has the calibrated lengths by construction, so this only acts on
//    single-sensor recordings.

#include <array>

#include "core/skeleton.hpp"

namespace tandem {

// Index = joint; [0] (the root) is zero.
using JointDirections = std::array<Vec3, kJointCount>;
using JointWeights = std::array<float, kJointCount>;  // per joint confidence in [0, 1]

// A limb shorter than this has no direction; the feature then keeps `fallback`'s value.
inline constexpr float kMinLimbLengthM = 1e-4f;

// The SDK infers a joint it cannot see from its neighbours and its last sighting: usually the
// right region, often centimetres off (the virtual SDK model: the limb frozen in its last-seen
// direction, with up to 6 cm bias). A quarter weight keeps some of that information while a
// stretch of guesses cannot outweigh measured frames; NotTracked positions carry none.
inline constexpr float kInferredWeight = 0.25f;

// Kinect v1 bone lengths vary by several percent with pose and jitter (the 8 cm hand by more);
// beyond 40 % a limb is not the limb.
inline constexpr float kLengthTolerance = 0.10f;
inline constexpr float kLengthRejection = 0.40f;

float stateWeight(TrackingState s) noexcept;

// The two joints whose positions give feature i, from and to (the pelvis, i a hip: HipLeft to
// HipRight; see above).
struct FeatureEnds {
  std::size_t from, to;
};
constexpr FeatureEnds featureEnds(std::size_t i) noexcept {
  constexpr std::size_t hipL = index(Joint::HipLeft), hipR = index(Joint::HipRight);
  if (i == hipL || i == hipR) return {hipL, hipR};
  return {static_cast<std::size_t>(parentOf(i)), i};
}

// The paper's features.
void jointDirections(const Skeleton& s, JointDirections& out,
                     const JointDirections* fallback = nullptr) noexcept;

// The product's features and their confidences (see above); `fallback` (the previous frame's
// features) is kept where a feature has no confidence or no length.
// lengths: per joint the reference length of its feature's limb (the pelvis width for the hips),
// 0 or null: not checked.
void productFeatures(const Skeleton& s, JointDirections& out, JointWeights& weights,
                     const JointDirections* fallback = nullptr,
                     const std::array<float, kJointCount>* lengths = nullptr) noexcept;

}  // namespace tandem
