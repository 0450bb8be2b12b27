#pragma once
// Temporal smoothing of the tracked joints, the Kinect SDK's way (Azimi, "Skeletal Joint
// Smoothing White Paper", Microsoft 2012, section "Double exponential smoothing filter" with its
// jitter removal and deviation clamp): per joint, Holt's double exponential filter on positions
// (a level and a trend), a jitter radius under which a change is damped in proportion to its size,
// a forecast a share of the trend ahead, and the output never farther from the raw joint than the
// largest deviation.
// Latency budget: a joint moving at constant velocity is followed within 3 cm (the trend makes up
// for the level's lag; a joint moving less than the jitter radius per frame is damped and lags);
// whatever the motion, the output is never more than maxDeviationM (4 cm: a hand at 1.2 m/s for
// one frame) from the raw joint.
// The defaults are the SDK's (NUI_TRANSFORM_SMOOTH_PARAMETERS 0.5, 0.5, 0.5, 0.05 m, 0.04 m).
// Chosen on UTD-MHAD subjects 1-2 (eval tracking --real, arm, push, jog and lunge actions): the
// torso's frame-to-frame noise 1.49 cm unsmoothed, 1.11 cm with these; 0.6 / 0.4 / 0.4 / 10 cm /
// 5 cm gave 0.94 cm at the same accuracy there, but lagged the virtual Kinect's moving joints
// (its mean error 4.0 -> 4.2 cm), so the SDK's stay.
// \context Fixed size, no allocation; one per tracker.

#include <array>

#include "core/skeleton.hpp"

namespace tandem::tracking {

struct SmoothingOptions {
  bool enabled = true;
  float smoothing = 0.5f;   // weight of the forecast against the new measurement, 0..1
  float correction = 0.5f;  // weight of the newest change in the trend, 0..1
  float prediction = 0.5f;  // how many trends ahead the output forecasts
  float jitterRadiusM = 0.05f;
  float maxDeviationM = 0.04f;
};

class JointSmoother {
 public:
  explicit JointSmoother(const SmoothingOptions& options = {}) : options_(options) {}
  // Smooths the positions in place; a joint that is NotTracked, or the first frame after reset(),
  // starts its filter afresh.
  void apply(Skeleton& skeleton) noexcept;
  void reset() noexcept { frames_.fill(0); }

 private:
  SmoothingOptions options_;
  std::array<Vec3, kJointCount> raw_ = zeroJoints(), level_ = zeroJoints(), trend_ = zeroJoints();
  std::array<int, kJointCount> frames_{};  // frames filtered since the joint's filter started
};

}  // namespace tandem::tracking
