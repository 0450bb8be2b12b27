#pragma once
// Temporal smoothing of the tracked joints, the Kinect SDK's way (Azimi, "Skeletal Joint
// Smoothing White Paper", Microsoft 2012, section "Double exponential smoothing filter" with its
// jitter removal and deviation clamp): per joint, Holt's double exponential filter on positions
// (a level and a trend), a jitter radius under which a change is damped in proportion to its size,
// a forecast a share of the trend ahead, and the output never farther from the raw joint than the
// largest deviation.
// The white paper's advice (section "Choosing the filter's parameters"): filter each joint by how
// it moves. The trunk (hips, spine, shoulders, head) moves slowly and is fitted from many points
// whose noise it inherits as a whole; the limbs' ends move fast. So two sets: the limbs keep the
// SDK's defaults (NUI_TRANSFORM_SMOOTH_PARAMETERS 0.5, 0.5, 0.5, 0.05 m, 0.04 m), the trunk is
// smoothed harder within a tighter deviation clamp.
// Latency budget: a joint moving at constant velocity is followed within 3 cm (the trend makes up
// for the level's lag; a joint moving less than the jitter radius per frame is damped and lags);
// whatever the motion, the output is never more than maxDeviationM from the raw joint (limbs
// 4 cm: a hand at 1.2 m/s for one frame; trunk 3 cm).
// \context Fixed size, no allocation; one per tracker.

#include <array>

#include "core/skeleton.hpp"

namespace tandem::tracking {

struct SmoothingParameters {
  float smoothing = 0.5f;   // weight of the forecast against the new measurement, 0..1
  float correction = 0.5f;  // weight of the newest change in the trend, 0..1
  float prediction = 0.5f;  // how many trends ahead the output forecasts
  float jitterRadiusM = 0.05f;
  float maxDeviationM = 0.04f;
};

struct SmoothingOptions {
  bool enabled = true;
  SmoothingParameters limbs;  // elbows, wrists, hands, knees, ankles, feet: the SDK's defaults
  // HipCenter, Spine, ShoulderCenter, Head, the shoulders and the hips. Chosen on UTD-MHAD
  // subjects 1-2 (doc/tuning.md).
  SmoothingParameters trunk{0.7f, 0.3f, 0.3f, 0.10f, 0.20f};
  // The wrists and hands too; the tracker leaves them out where each hand is held as a track
  // (hand_track.hpp), their filter already.
  bool wristsAndHands = true;
};

// The joints the trunk's parameters smooth.
bool isTrunkJoint(std::size_t joint) noexcept;
bool isWristOrHand(std::size_t joint) noexcept;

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
