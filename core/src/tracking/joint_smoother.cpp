#include "core/tracking/joint_smoother.hpp"

namespace tandem::tracking {

bool isTrunkJoint(std::size_t joint) noexcept {
  switch (static_cast<Joint>(joint)) {
    case Joint::HipCenter:
    case Joint::Spine:
    case Joint::ShoulderCenter:
    case Joint::Head:
    case Joint::ShoulderLeft:
    case Joint::ShoulderRight:
    case Joint::HipLeft:
    case Joint::HipRight:
      return true;
    default:
      return false;
  }
}

bool isWristOrHand(std::size_t joint) noexcept {
  const auto j = static_cast<Joint>(joint);
  return j == Joint::WristLeft || j == Joint::HandLeft || j == Joint::WristRight ||
         j == Joint::HandRight;
}

void JointSmoother::apply(Skeleton& skeleton) noexcept {
  if (!options_.enabled) return;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const SmoothingParameters& o = isTrunkJoint(j) ? options_.trunk : options_.limbs;
    Vec3& p = skeleton.position[j];
    if (!options_.wristsAndHands && isWristOrHand(j)) continue;
    if (skeleton.state[j] == TrackingState::NotTracked) {
      frames_[j] = 0;
      continue;
    }
    const Vec3 raw = p;
    Vec3 level, trend;
    if (frames_[j] == 0) {
      level = raw;
      trend = Vec3::Zero();
    } else if (frames_[j] == 1) {
      level = 0.5f * (raw + raw_[j]);
      trend = o.correction * (level - level_[j]) + (1.0f - o.correction) * trend_[j];
    } else {
      // Jitter removal: a change within the radius counts in proportion to its size.
      Vec3 x = raw;
      const float step = (raw - level_[j]).norm();
      if (step <= o.jitterRadiusM && o.jitterRadiusM > 0) {
        const float k = step / o.jitterRadiusM;
        x = k * raw + (1.0f - k) * level_[j];
      }
      // Holt: the level between the measurement and the last forecast, the trend from its change.
      level = (1.0f - o.smoothing) * x + o.smoothing * (level_[j] + trend_[j]);
      trend = o.correction * (level - level_[j]) + (1.0f - o.correction) * trend_[j];
    }
    Vec3 out = level + o.prediction * trend;
    // Never farther than the largest deviation from the raw joint.
    const Vec3 off = out - raw;
    const float len = off.norm();
    if (len > o.maxDeviationM && len > 0) out = raw + off * (o.maxDeviationM / len);
    raw_[j] = raw;
    level_[j] = level;
    trend_[j] = trend;
    frames_[j] = frames_[j] < 2 ? frames_[j] + 1 : 2;
    if (out.allFinite()) p = out;
  }
}

}  // namespace tandem::tracking
