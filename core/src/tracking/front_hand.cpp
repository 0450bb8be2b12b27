// The hand held in front of the torso, on the depth (hand_finder.hpp).

#include <algorithm>
#include <cstdint>
#include <span>

#include "body_tracker_parts.hpp"
#include "core/tracking/hand_finder.hpp"
#include "core/tracking/model_fit.hpp"

namespace tandem::tracking {

using namespace detail;

namespace {

// A point this far in front of the torso's drawn front surface is an arm's: a forearm is about
// 4 cm thick, the chest fitted within a few centimetres, a belly stands out further than the
// model's elliptic cross-section. Chosen on UTD-MHAD subjects 1-2 (doc/tuning.md: 8 cm placed
// fewer hands within 10 cm of the SDK's, 12 cm as many as 18 cm with more frame-to-frame noise).
constexpr float kInFrontM = 0.18f;
// How far a point may lie across the body's middle and still be this arm's (hands meeting in a
// clap lie on the middle line).
constexpr float kAcrossMiddleM = 0.04f;
// The palm's centre: the mean of the layer's points within this many hand lengths (wrist to palm
// centre) of its front, the fingers and the palm the sensor sees (doc/tuning.md: 2 hand lengths
// within half a point of it).
constexpr float kPalmReach = 1.2f;
// cos 30 degrees: the torso's forward direction within this of the view ray back to the sensor.
constexpr float kFacingCos = 0.866f;

}  // namespace

bool HandFinder::handInFront(const ModelFit& fit, std::size_t arm, Vec3& hand) const noexcept {
  const BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();
  const std::span<const Vec3> points = fit.points();
  const std::span<const std::int8_t> parts = fit.parts();
  const Vec3 s = pose.joint[idx(arm == 0 ? J::ShoulderLeft : J::ShoulderRight)];
  const Vec3 hc = pose.joint[idx(J::HipCenter)];
  // Only a person facing the sensor: their arm held in front lies over the chest in the image,
  // foreshortened, where the fit loses it. Turned away, in front of the torso lies beside it in
  // the image, where the fit follows the arm (the virtual Kinect's brush knee: doc/tuning.md).
  if (pose.fwd.dot(-hc.normalized()) < kFacingCos) return false;
  const Vec3 outward = arm == 0 ? pose.left : Vec3(-pose.left);
  // The torso's base and length as the fit draws it (body_tracker_parts.hpp, torsoShape).
  const Vec3 base = hc - pose.up * model.hipDrop;
  const float torsoLength = model.partLength(Part::Torso);
  const float reach = model.upperArm + model.forearm + 2.0f * model.hand;
  const auto upper = static_cast<std::int8_t>(arm == 0 ? Part::UpperArmL : Part::UpperArmR);
  const auto lower = static_cast<std::int8_t>(arm == 0 ? Part::ForearmL : Part::ForearmR);
  // How far point i stands out in front of the torso, where it belongs to the layer: not a point
  // the other arm or a leg explains; above the hips and below the head's top (lower, in front of
  // the torso, lie a seated person's thighs); on this arm's side; within the arm's reach.
  auto inLayer = [&](std::size_t i, float& front) {
    const std::int8_t part = parts[i];
    if (part > static_cast<std::int8_t>(Part::Head) && part != upper && part != lower) return false;
    const Vec3& p = points[i];
    const Vec3 q = p - base;
    const float along = q.dot(pose.up);
    if (along < model.hipDrop || along > torsoLength + model.neck) return false;
    if ((p - hc).dot(outward) < -kAcrossMiddleM) return false;
    front = q.dot(pose.fwd) - model.torsoLean * std::min(along, torsoLength) - model.torsoHalfDepth;
    return front >= kInFrontM && (p - s).squaredNorm() <= reach * reach;
  };
  float best = -1e9f;
  std::size_t n = 0, tip = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    float front = 0;
    if (!inLayer(i, front)) continue;
    ++n;
    if (front > best) {
      best = front;
      tip = i;
    }
  }
  if (n < options_.minPoints) return false;
  const Vec3 t = points[tip];
  const float r = kPalmReach * model.hand;
  Vec3 sum = Vec3::Zero();
  std::size_t m = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    float front = 0;
    if ((points[i] - t).squaredNorm() > r * r || !inLayer(i, front)) continue;
    sum += points[i];
    ++m;
  }
  if (m == 0) return false;
  hand = sum / static_cast<float>(m);
  return hand.allFinite();
}

}  // namespace tandem::tracking
