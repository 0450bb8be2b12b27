// The hand held in front of the torso, on the depth (hand_finder.hpp).

#include <algorithm>
#include <cmath>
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
// Where the fitted hand hangs or lies behind the torso's front (the fit left the arm), this far
// already. The drawn front lies on the person's own: on UTD-MHAD subjects 1-2 the torso's middle
// points stand out of it by 1 cm at their 90th percentile (0.3-1.9 cm from frame to frame), so a
// forearm held 6-12 cm in front of the belly or chest (a jog's, a guard's, a clap's) stands clear
// of it. Chosen on subjects 1-2 with the head's points left out (4 to 18 cm: the hands and wrists
// within 10 cm of the SDK's rose as it fell, 5 cm the best of the four; doc/tuning.md). Not for a
// fitted hand held in front of the chest: there the fit follows the arm, and the front of a
// forearm crossed in front of the chest is its elbow's side.
constexpr float kLeftBehindInFrontM = 0.05f;
// The torso's own points stand out of its drawn front by less than this (the depth's slope below).
constexpr float kTorsoSurfaceM = 0.09f;
// How far a point may lie across the body's middle and still be this arm's (hands meeting in a
// clap lie on the middle line).
constexpr float kAcrossMiddleM = 0.04f;
// The layer reaches this far under HipCenter: a forearm held forward at the waist (a jog, a walk's
// swing, a curl's start, a clap low) holds its hand 0-20 cm under the SDK's HipCenter, where the
// fit leaves the arm hanging (UTD-MHAD subjects 1-2: 5 cm placed fewer hands within 10 cm of the
// SDK's than 10 cm, 20 cm as many; doc/tuning.md).
constexpr float kBelowHipsM = 0.10f;
// The palm's centre: the mean of the layer's points within this many hand lengths (wrist to palm
// centre) of its front, the fingers and the palm the sensor sees (doc/tuning.md: 2 hand lengths
// within half a point of it).
constexpr float kPalmReach = 1.2f;
// cos 30 degrees: the torso's forward direction within this of the view ray back to the sensor.
constexpr float kFacingCos = 0.866f;
// The torso's visible surface: its depth rises across the view by at most this per metre
// sideways. A flat front turned by an angle rises by its tangent, a rounder one by less: 0.25 is
// a flat front turned 14 degrees, a rounded chest turned further. Chosen on UTD-MHAD subjects 1-2
// (0.2 placed fewer left hands within 10 cm of the SDK's; 3-4 choose the same: doc/tuning.md); the
// virtual brush knee's turned people, whose hands it keeps from a front hand, measure 0.27-0.36
// there, their facing frames within 0.23.
constexpr float kMostDepthSlope = 0.25f;
// Fewer torso points than this tell no slope (the torso is then taken as facing).
constexpr double kLeastSlopePoints = 10;

// The slope of the torso's visible surface across the view: depth away from the sensor per metre
// towards the image's right, by least squares over the torso's points between the hips and the
// shoulders that stand out from its drawn front surface by less than an arm would.
float torsoDepthSlope(const ModelFit& fit) noexcept {
  const BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();
  const std::span<const Vec3> points = fit.points();
  const std::span<const std::int8_t> parts = fit.parts();
  const Vec3 hc = pose.joint[idx(J::HipCenter)];
  const TorsoFront torso(hc, pose.up, pose.fwd, model);
  // The view ray to the hips and the sideways direction, both square to the body's up.
  const Vec3 view = (hc - pose.up * hc.dot(pose.up)).normalized();
  const Vec3 across = pose.up.cross(view).normalized();
  double n = 0, sx = 0, sz = 0, sxx = 0, sxz = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (parts[i] != static_cast<std::int8_t>(Part::Torso)) continue;
    const float along = torso.along(points[i]);
    if (along < model.hipDrop || along > torso.length) continue;
    if (torso.standOut(points[i], along) > kTorsoSurfaceM) continue;
    const Vec3 d = points[i] - hc;
    const double x = d.dot(across), z = d.dot(view);
    n += 1;
    sx += x;
    sz += z;
    sxx += x * x;
    sxz += x * z;
  }
  if (n < kLeastSlopePoints) return 0.0f;
  const double spread = sxx / n - (sx / n) * (sx / n);
  if (!(spread > 1e-6)) return 0.0f;
  return static_cast<float>((sxz / n - (sx / n) * (sz / n)) / spread);
}

}  // namespace

// Only a person facing the sensor: their arm held in front lies over the chest in the image,
// foreshortened, where the fit loses it. Turned away, in front of the torso lies beside it in the
// image, where the fit follows the arm, and the other arm's hand pushed across the body stands out
// on this arm's side. The fitted torso alone does not tell a chest twisted over the hips: in the
// virtual brush knee it faced the sensor within 8 degrees where the shoulders' line was turned 48,
// and each arm took the other's hand (doc/tuning.md); the torso's own depth shows the turn.
bool HandFinder::facesTheSensor(const ModelFit& fit) noexcept {
  const BodyPose& pose = fit.pose();
  if (pose.fwd.dot(-pose.joint[idx(J::HipCenter)].normalized()) < kFacingCos) return false;
  return std::abs(torsoDepthSlope(fit)) <= kMostDepthSlope;
}

bool HandFinder::handInFront(const ModelFit& fit, std::size_t arm, bool leftBehind,
                             Vec3& hand) const noexcept {
  const BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();
  const std::span<const Vec3> points = fit.points();
  const std::span<const std::int8_t> parts = fit.parts();
  const Vec3 s = pose.joint[idx(arm == 0 ? J::ShoulderLeft : J::ShoulderRight)];
  const Vec3 hc = pose.joint[idx(J::HipCenter)];
  const Vec3 outward = arm == 0 ? pose.left : Vec3(-pose.left);
  const TorsoFront torso(hc, pose.up, pose.fwd, model);
  const float reach = model.upperArm + model.forearm + 2.0f * model.hand;
  const auto upper = static_cast<std::int8_t>(arm == 0 ? Part::UpperArmL : Part::UpperArmR);
  const auto lower = static_cast<std::int8_t>(arm == 0 ? Part::ForearmL : Part::ForearmR);
  const float standOut = leftBehind ? kLeftBehindInFrontM : kInFrontM;
  // How far point i stands out in front of the torso, where it belongs to the layer: not a point
  // the head, the other arm or a leg explains (a person bending forward holds the head ahead of
  // the chest: taken, UTD-MHAD's hanging hands were put there); from kBelowHipsM under the hips to
  // the head's top (lower, in front of the torso, lie a seated person's thighs); on this arm's
  // side; within the arm's reach.
  auto inLayer = [&](std::size_t i, float& front) {
    const std::int8_t part = parts[i];
    if (part == static_cast<std::int8_t>(Part::Head)) return false;
    if (part > static_cast<std::int8_t>(Part::Head) && part != upper && part != lower) return false;
    const Vec3& p = points[i];
    const float along = torso.along(p);
    if (along < model.hipDrop - kBelowHipsM || along > torso.length + model.neck) return false;
    if ((p - hc).dot(outward) < -kAcrossMiddleM) return false;
    front = torso.standOut(p, along);
    return front >= standOut && (p - s).squaredNorm() <= reach * reach;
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
