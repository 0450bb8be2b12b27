#pragma once
// One hand held as a track from frame to frame (SPEC §4): a constant-velocity Kalman filter on
// its position (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and
// Navigation", 2001, section 6.3.2: the discretised continuous white-noise acceleration model),
// updated by whichever placement the frame offers (the fitted hand, the far end of the forearm's
// points, the front of the points held in front of the torso), each with its own measurement
// noise. A placement farther from the track than a hand moves (maxSpeed since the last accepted
// placement, beyond that placement's own deviation) or than the track's own uncertainty allows
// (gateSigmas of the innovation's deviation) is not taken: the placements never take turns, the
// reported hand is the track.
// The track starts again on the frame's placement when none has been taken for a few frames;
// while none is taken, the hand's speed decays (unseenSpeedKept per frame).
// The three axes share one covariance (the measurement noise is isotropic), so the state is a
// position, a velocity and a 2x2 covariance.
// Latency: a hand moving at constant velocity is followed without steady-state lag (the velocity
// is estimated); at constant acceleration a the steady-state lag is (1 - alpha) / beta a T^2 (the
// alpha-beta filter's, Kalata 1984), at 30 Hz with the defaults 1.0 cm at 10 m/s^2 for a depth
// placement (alpha 0.68, beta 0.36) and 1.9 cm for the fitted hand (alpha 0.58, beta 0.25); the
// placements' white noise is damped to 0.5 (depth) and 0.4 (fitted) of its deviation from frame
// to frame. The tracker smooths the hands no further (joint_smoother.hpp).
// \context Fixed size, no allocation.

#include <cstdint>

#include "core/skeleton.hpp"

namespace tandem::tracking {

struct HandTrackOptions {
  bool enabled = true;  // whether the hand finder holds its hands as tracks (hand_finder.hpp)
  // The white acceleration's spectral density, (m/s^2)^2 per Hz: about sqrt(q / T) = 17 m/s^2 of
  // change in acceleration from one frame to the next at 30 Hz. Chosen on UTD-MHAD subjects 1-2
  // (doc/tuning.md: 3 damped more and placed fewer hands within 10 cm of the SDK's).
  float accelerationDensity = 10.0f;
  float maxSpeedMps = 7.5f;   // a hand moves at most this fast (a punch, a throw)
  // The innovation gate, in its own deviations: 3.37, the chi-square's 99 % point for three
  // degrees of freedom (11.34), square-rooted.
  float gateSigmas = 3.37f;
  int restartFrames = 3;      // no placement taken this many frames: the track starts again
  // Each frame after the first that no placement is taken, the hand keeps this share of its
  // speed: a hand unseen slows down (a swing, a reach ends within a few frames) instead of
  // flying on at the speed it last had until the track is lost and jumps back to a placement.
  // Chosen on UTD-MHAD subjects 1-2 over 1 (constant velocity), 0.25 and 0 (doc/tuning.md).
  float unseenSpeedKept = 0.5f;
};

// The measurement noise of each kind of placement (its deviation, m).
struct HandPlacementNoise {
  float fittedM = 0.06f;  // the fitted model's hand: its forearm's direction, the model's lengths
  float foundM = 0.03f;   // the far end of the forearm's points, a hand's length back
  float frontM = 0.03f;   // the front of the layer of points in front of the torso
};

class HandTrack {
 public:
  explicit HandTrack(const HandTrackOptions& options = {}) : options_(options) {}
  void reset() noexcept {
    started_ = false;
    pendingFrames_ = 0;
  }
  bool started() const noexcept { return started_; }
  // The next frame, dtS after the last: the track's position moves on by its velocity.
  void predict(float dtS) noexcept;
  // A placement with its deviation: true where it is taken (within the gates), the track moved
  // towards it by the Kalman gain. Before the track has started it starts there.
  // gate: which gates it must pass (None: the track lost, it moves there by the Kalman gain).
  enum class Gate : std::uint8_t { None, Speed, SpeedAndInnovation };
  bool update(const Vec3& placed, float deviationM,
              Gate gate = Gate::SpeedAndInnovation) noexcept;
  // The frame's own placement: update(); where it is not taken but the frames before placed the
  // hand alike (within a hand's move of each other) for restartFrames in a row, the track starts
  // again there (the placement has found the hand; the track followed another).
  bool take(const Vec3& placed, float deviationM, Gate gate = Gate::SpeedAndInnovation) noexcept;
  // After the frame's updates: true where the track has gone restartFrames without a placement
  // (the caller starts it again on the frame's best placement: restart()).
  bool lost() const noexcept { return started_ && missed_ >= options_.restartFrames; }
  void restart(const Vec3& placed, float deviationM) noexcept;
  // Ends the frame's updates: counts a frame with none taken.
  void endFrame() noexcept { missed_ = takenThisFrame_ ? 0 : missed_ + 1; }
  const Vec3& position() const noexcept { return position_; }
  const Vec3& velocity() const noexcept { return velocity_; }

 private:
  HandTrackOptions options_;
  bool started_ = false, takenThisFrame_ = false;
  int missed_ = 0, pendingFrames_ = 0;
  Vec3 pending_ = Vec3::Zero();  // the last placement not taken
  float sinceTakenS_ = 0;  // time since the last placement taken
  Vec3 position_ = Vec3::Zero(), velocity_ = Vec3::Zero();
  Vec3 lastTaken_ = Vec3::Zero();
  float lastDeviationM_ = 0;  // the deviation of the placement last taken
  // The covariance of (position, velocity) along each axis.
  float pp_ = 0, pv_ = 0, vv_ = 0;
};

}  // namespace tandem::tracking
