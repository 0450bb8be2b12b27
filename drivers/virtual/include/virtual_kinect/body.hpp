#pragma once
// The virtual person's body (SPEC §3.2): anthropometric segment lengths from stature and a surface
// that is deliberately richer than a tracker's capsules: tapered limbs with muscle bulges (each a
// dense chain of spheres whose radius follows a profile), a torso of three oriented ellipsoids
// (chest, abdomen, pelvis) with shoulder caps, an ellipsoid head, feet and hands.
// Ratios after Drillis & Contini / Winter, "Biomechanics and Motor Control of Human Movement".

#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Geometry>

#include "core/skeleton.hpp"

namespace tandem::virt {

// Stature 1.50-1.95 m; breadth scales widths and girths (0.85 slim .. 1.25 broad).
struct BodyShape {
  float stature = 1.75f;
  float breadth = 1.0f;
  // Arm length against the anthropometric one (upper arm, forearm and hand together): people
  // differ from the average proportions by a few percent of the stature; a tracker must measure
  // them, not assume them.
  float armScale = 1.0f;
};

// Segment lengths (metres) of one body, as the 20-joint skeleton sees them.
struct BodyDimensions {
  float stature = 1.75f;
  float breadth = 1.0f;
  float hipHalfWidth = 0, hipDrop = 0;          // HipCenter to HipLeft/Right
  float thigh = 0, shin = 0, ankleHeight = 0, footLength = 0;
  float spineLower = 0, spineUpper = 0, neckHead = 0;  // HipCenter-Spine-ShoulderCenter-Head
  float shoulderHalfWidth = 0, shoulderDrop = 0;
  float upperArm = 0, forearm = 0, hand = 0;
  float legLength() const { return thigh + shin + ankleHeight; }
  // Scale of this body against the nominal 1.75 m one.
  float scale() const { return stature / 1.75f; }
};

BodyDimensions dimensionsFor(const BodyShape& shape);

// Body part a surface primitive belongs to (the label image, the snapping of the SDK model).
enum class BodyPart : std::uint8_t {
  None, Head, Neck, Chest, Abdomen, Pelvis,
  UpperArmLeft, ForearmLeft, HandLeft, UpperArmRight, ForearmRight, HandRight,
  ThighLeft, ShinLeft, FootLeft, ThighRight, ShinRight, FootRight,
};
inline constexpr std::size_t kBodyPartCount = 18;

struct SpherePrim {
  Vec3 centre;
  float radius;
  BodyPart part;
};

// x in the ellipsoid is inside when |toUnit * (x - centre)| <= 1.
struct EllipsoidPrim {
  Vec3 centre;
  Mat3 toUnit;
  float boundRadius;
  BodyPart part;
};

inline constexpr std::size_t kMaxSpheres = 512;
inline constexpr std::size_t kMaxEllipsoids = 8;

// The surface of one posed body in some frame (the frame of the joints it was built from).
// Fixed capacity: building never allocates.
struct BodySurface {
  std::array<SpherePrim, kMaxSpheres> spheres{};
  std::array<EllipsoidPrim, kMaxEllipsoids> ellipsoids{};
  std::size_t sphereCount = 0;
  std::size_t ellipsoidCount = 0;
};

// Builds the surface around 20 joint positions given in a frame whose "up" for the body is
// recovered from the joints themselves (so it works in the room, sensor or camera frame).
void buildSurface(const std::array<Vec3, kJointCount>& joints, const BodyShape& shape,
                  BodySurface& out) noexcept;

// How deep under the skin each joint lies at most (metres): the "near the joint" of visibility.
float jointDepthRadius(std::size_t joint, const BodyShape& shape) noexcept;

}  // namespace tandem::virt
