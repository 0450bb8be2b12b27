// An arm whose forearm lies well in front of the torso, along or near a sensor's view ray
// (limb_search.hpp): a bar curl's upper arm swung towards the sensor, a forearm pointing at a side
// sensor. Seen from there the upper arm hides behind the forearm or foreshortens to a few points,
// and the fit keeps the arm hanging or folded: the forearm drawn from a hanging elbow to the hand
// explains the forearm's points almost as well as the true one. The forearm's own points are a
// line in front of the torso; the elbow lies on that line, the upper arm's length from the
// shoulder (two-bone geometry with the forearm's line given), whatever the depth shows of the
// upper arm.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>

#include <Eigen/Eigenvalues>

#include "body_tracker_parts.hpp"
#include "core/tracking/limb_search.hpp"
#include "core/tracking/model_fit.hpp"

namespace tandem::tracking {

using namespace detail;

namespace {

// In front of the torso's front surface by more than this: the forearm's, not the chest's (the
// chest's surface is fitted within a few cm, a forearm resting on it is about 4 cm thick).
constexpr float kInFrontM = 0.06f;
// How far a point may lie across the body's middle and still be this arm's.
constexpr float kAcrossMiddleM = 0.04f;
// A line: the points' spread along their main axis this many times that across it (standard
// deviations); a forearm 6 cm thick and 25 cm long spreads about 4 times more along.
constexpr float kLineRatio = 2.5f;
// The points span at least this share of the forearm: a shorter blob leaves its axis open.
constexpr float kLeastSpan = 0.5f;
// The elbow lies no farther than this behind the line's near end (its points begin there).
constexpr float kElbowSlackM = 0.06f;
// A placement folding the forearm back onto the upper arm past 145 degrees is none: recoverLimbs()
// searches such an arm afresh as folded back (and a forearm's line runs past its shoulder there).
constexpr float kFoldedBackCos = -0.819f;
// A forearm held low in front of the hips (marching's swing seen by a side sensor) reaches this
// far under HipCenter; its points there count only where the fit gives them to no other part (the
// thighs' and the pelvis's are the legs' and the torso's). UTD-MHAD subjects 1-2: 5, 10 and 15 cm
// alike, 10 the most joints within 10 cm of the SDK's (doc/tuning.md).
constexpr float kBelowHipsM = 0.10f;
// The forearm's points lie outward of the body's middle by this share of the shoulders' half
// width: a person bending forward over an upright torso's model shows the chest itself as a
// strip in front of it, on the middle line.
constexpr float kLeastOutward = 0.4f;

}  // namespace

std::size_t LimbSearch::armAlongRay(const ModelFit& fit, std::size_t arm, std::size_t minPoints,
                                    std::array<ArmPlacement, 2>& placements) const noexcept {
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
  // The forearm's axis lies its mean visible depth behind its surface points.
  const float shift = kFrontHalfMean * model.forearmRadius;
  // The points' mean and scatter (two passes: the scatter about the mean).
  Vec3 mean = Vec3::Zero();
  std::size_t n = 0;
  auto forearmPoint = [&](std::size_t i, Vec3& axis) {
    const std::int8_t part = parts[i];
    if (part > static_cast<std::int8_t>(Part::Head) && part != upper && part != lower) return false;
    const Vec3& p = points[i];
    const float along = torso.along(p);
    if (along < model.hipDrop - kBelowHipsM || along > torso.length + model.neck) return false;
    if (along < model.hipDrop && part >= 0 && part != upper && part != lower) return false;
    if ((p - hc).dot(outward) < -kAcrossMiddleM) return false;
    if (torso.standOut(p, along) < kInFrontM) return false;
    if ((p - s).squaredNorm() > reach * reach) return false;
    axis = p + p.normalized() * shift;
    return true;
  };
  Vec3 q;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!forearmPoint(i, q)) continue;
    mean += q;
    ++n;
  }
  if (n < minPoints) return 0;
  mean /= static_cast<float>(n);
  if ((mean - hc).dot(outward) < kLeastOutward * model.shoulderHalf) return 0;
  Mat3 scatter = Mat3::Zero();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!forearmPoint(i, q)) continue;
    scatter += (q - mean) * (q - mean).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter);
  const Vec3 values = eig.eigenvalues();
  Vec3 d = eig.eigenvectors().col(2);
  if (!d.allFinite() || !(values(2) > kLineRatio * kLineRatio * std::max(values(1), 0.0f)))
    return 0;
  d.normalize();
  float t0 = 1e9f, t1 = -1e9f;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!forearmPoint(i, q)) continue;
    const float t = (q - mean).dot(d);
    t0 = std::min(t0, t);
    t1 = std::max(t1, t);
  }
  if (t1 - t0 < kLeastSpan * model.forearm) return 0;
  // The elbow: where the line meets the sphere of the upper arm's length about the shoulder,
  // |mean + t d - s| = upperArm. Each meeting point lying at one end of the points, the forearm
  // and hand running from it over the points, is a placement.
  const Vec3 m = mean - s;
  const float b = d.dot(m);
  const float disc = b * b - (m.squaredNorm() - model.upperArm * model.upperArm);
  if (disc < 0) return 0;
  const float root = std::sqrt(disc);
  const float span = model.forearm + 2.0f * model.hand + kElbowSlackM;
  std::size_t count = 0;
  for (const float t : {-b - root, -b + root}) {
    // The forearm runs from the elbow towards the points' other end.
    float dir = 0;
    if (t <= t0 + kElbowSlackM && t1 - t <= span) dir = 1;
    if (t >= t1 - kElbowSlackM && t - t0 <= span) dir = -1;
    if (dir == 0) continue;
    const Vec3 elbow = mean + d * t;
    const Vec3 wrist = elbow + d * (dir * model.forearm);
    if ((elbow - s).normalized().dot(d * dir) < kFoldedBackCos) continue;
    placements[count++] = {elbow, wrist};
  }
  // The elbow nearer the model's first: where the depth tells the two apart no better (the upper
  // arm hidden either way), the arm stays on the side it was.
  const Vec3& was = pose.joint[idx(arm == 0 ? J::ElbowLeft : J::ElbowRight)];
  if (count == 2 &&
      (placements[1].elbow - was).squaredNorm() < (placements[0].elbow - was).squaredNorm())
    std::swap(placements[0], placements[1]);
  return count;
}

}  // namespace tandem::tracking
