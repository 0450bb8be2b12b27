// The arm reaching towards the sensor (limb_search.hpp): a push, a punch, a clap, a catch. Its
// forearm and hand lie well in front of the torso, foreshortened onto the chest in the image, and
// farther than outlierM from every part of an arm still drawn hanging: no point is assigned to
// that arm, so the fit never follows it there. The hand is found from the depth instead, as the
// near layer's point farthest from the shoulder, of the points that no other limb explains.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "body_tracker_parts.hpp"
#include "core/tracking/limb_search.hpp"
#include "core/tracking/model_fit.hpp"

namespace tandem::tracking {

using namespace detail;

namespace {

// In front of the torso's front surface by more than this: not the torso's, nor an arm hanging
// beside it (a forearm is about 4 cm thick, the chest's surface is fitted within a few cm).
constexpr float kInFrontM = 0.12f;
// How far a point may lie across the body's middle and still be this arm's (hands meeting in a
// clap lie on the middle line).
constexpr float kAcrossMiddleM = 0.04f;
// The hand this share of the arm's reach (to the fingertips) from the shoulder: stretched out.
constexpr float kStretched = 0.75f;

}  // namespace

bool LimbSearch::forwardReach(const ModelFit& fit, std::size_t arm, std::size_t minPoints,
                              Vec3& hand) const noexcept {
  const BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();
  const std::span<const Vec3> points = fit.points();
  const Vec3 s = pose.joint[idx(arm == 0 ? J::ShoulderLeft : J::ShoulderRight)];
  const Vec3 hc = pose.joint[idx(J::HipCenter)];
  const Vec3 outward = arm == 0 ? pose.left : Vec3(-pose.left);
  const TorsoFront torso(hc, pose.up, pose.fwd, model);
  const float reach = model.upperArm + model.forearm + 2.0f * model.hand;
  const std::span<const std::int8_t> parts = fit.parts();
  const auto upper = static_cast<std::int8_t>(arm == 0 ? Part::UpperArmL : Part::UpperArmR);
  const auto lower = static_cast<std::int8_t>(arm == 0 ? Part::ForearmL : Part::ForearmR);
  std::size_t n = 0;
  float far2 = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    // Not a point the other arm or a leg explains (a hand drawing across the body's middle, a
    // knee raised in front of the hips).
    const std::int8_t part = parts[i];
    if (part > static_cast<std::int8_t>(Part::Head) && part != upper && part != lower) continue;
    const Vec3& p = points[i];
    const float along = torso.along(p);
    // Beside the torso above the hips (lower, in front of the torso, lie a seated person's
    // thighs).
    if (along < model.hipDrop || along > torso.length + model.neck) continue;
    if ((p - hc).dot(outward) < -kAcrossMiddleM) continue;
    if (torso.standOut(p, along) < kInFrontM) continue;
    const float d2 = (p - s).squaredNorm();
    if (d2 > reach * reach) continue;
    ++n;
    if (d2 > far2) {
      far2 = d2;
      hand = p;
    }
  }
  // Only an arm stretched out towards its hand: a bent arm's hand near the body (a clap, a jog)
  // leaves its elbow anywhere on a wide circle, which the points in front of the torso do not
  // tell; the fit follows such an arm from its upper arm.
  return n >= minPoints && far2 >= kStretched * kStretched * reach * reach;
}

}  // namespace tandem::tracking
