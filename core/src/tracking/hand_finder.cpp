// The hand placed on the depth (hand_finder.hpp).

#include "core/tracking/hand_finder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "body_tracker_parts.hpp"
#include "core/tracking/model_fit.hpp"

namespace tandem::tracking {

using namespace detail;

namespace {

// A hand hangs when it lies no higher than this above HipCenter and no farther than this in front
// of the torso's front surface: beside the thigh (the hanging SDK hand is 5-15 cm under HipCenter).
constexpr float kHangingAboveHipM = 0.05f;
constexpr float kHangingInFrontM = 0.10f;

// The fitted hand within this of the found one agrees with the depth (the virtual Kinect's fitted
// hands lie 2-3 cm from the truth); the found one is blended in over the next kBlendM.
constexpr float kAgreeM = 0.03f;
constexpr float kBlendM = 0.03f;

struct Arm {
  J shoulder, elbow, wrist, hand;
  Part forearm;
};
constexpr std::array<Arm, 2> kArms = {{
    {J::ShoulderLeft, J::ElbowLeft, J::WristLeft, J::HandLeft, Part::ForearmL},
    {J::ShoulderRight, J::ElbowRight, J::WristRight, J::HandRight, Part::ForearmR},
}};

}  // namespace

void HandFinder::place(const ModelFit& fit, std::array<Vec3, kJointCount>& joint) noexcept {
  if (!options_.enabled) return;
  const BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();
  const std::span<const Vec3> points = fit.points();
  const std::span<const std::int8_t> parts = fit.parts();
  const Vec3 hc = pose.joint[idx(J::HipCenter)];
  const float torsoLength = model.partLength(Part::Torso);
  const Vec3 base = hc - pose.up * model.hipDrop;
  for (std::size_t a = 0; a < kArms.size(); ++a) {
    const Arm& arm = kArms[a];
    const Vec3 e = pose.joint[idx(arm.elbow)];
    const Vec3 h = pose.joint[idx(arm.hand)];
    // Hanging beside the thigh: left to the fit.
    const Vec3 q = h - base;
    const float along = std::clamp(q.dot(pose.up), 0.0f, torsoLength);
    const float front = q.dot(pose.fwd) - model.torsoLean * along - model.torsoHalfDepth;
    if ((h - hc).dot(pose.up) < kHangingAboveHipM && front < kHangingInFrontM) {
      known_[a] = false;
      continue;
    }
    const Vec3 axis = h - e;
    const float length = axis.norm();
    if (!(length > 1e-3f)) continue;
    const Vec3 u = axis / length;
    // The far end of the forearm's points along its axis (the fingertips' surface).
    const auto forearm = static_cast<std::int8_t>(arm.forearm);
    float far = -1e9f;
    std::size_t n = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (parts[i] != forearm) continue;
      far = std::max(far, (points[i] - e).dot(u));
      ++n;
    }
    if (n < options_.minPoints) continue;
    // The palm's centre a hand's length back from the far end; across the axis, the centre of
    // the points of that last hand's length (the blob's own centre line, not the model's), on the
    // surface the sensor sees: the SDK's hand lies there, not on the forearm's axis behind it
    // (doc/tuning.md: pushed back to the axis, the hands of UTD-MHAD subjects 1-2 lay a further
    // 0.4-1.1 cm behind the SDK's, and fewer of them within 10 cm).
    const float palm = far - model.hand;
    Vec3 across = Vec3::Zero();
    std::size_t m = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (parts[i] != forearm) continue;
      const Vec3 d = points[i] - e;
      const float t = d.dot(u);
      if (t < palm - model.hand) continue;
      across += d - u * t;
      ++m;
    }
    if (m == 0 || !(palm > 0.0f)) continue;
    across /= static_cast<float>(m);
    Vec3 found = e + u * palm + across;
    if (!found.allFinite()) continue;
    if (known_[a] && (found - last_[a]).norm() > options_.maxStepM) {
      known_[a] = false;  // a jump: the fitted hand this frame, the next one judged afresh
      continue;
    }
    last_[a] = found;
    known_[a] = true;
    // Where the fitted hand already agrees with the depth's within the fit's own noise it stays;
    // farther off, the found hand is taken, blended in over kBlendM so that it does not jump.
    const float off = (found - h).norm();
    const float w = std::clamp((off - kAgreeM) / kBlendM, 0.0f, 1.0f);
    const Vec3 placed = h + w * (found - h);
    const Vec3 dir = (placed - e).normalized();
    joint[idx(arm.hand)] = placed;
    joint[idx(arm.wrist)] = placed - dir * model.hand;
  }
}

}  // namespace tandem::tracking
