// One hand held as a track (hand_track.hpp).

#include "core/tracking/hand_track.hpp"

#include <cmath>

namespace tandem::tracking {

void HandTrack::predict(float dtS) noexcept {
  takenThisFrame_ = false;
  if (!started_) return;
  sinceTakenS_ += dtS;
  // Unseen since the frame before last: the hand slows down (HandTrackOptions::unseenSpeedKept);
  // its uncertainty grows as at constant velocity.
  if (missed_ > 0) velocity_ *= options_.unseenSpeedKept;
  position_ += velocity_ * dtS;
  // P <- F P F' + Q, F = [1 dt; 0 1], Q = q [dt^3/3 dt^2/2; dt^2/2 dt] (Bar-Shalom et al.,
  // eq. 6.3.2-4).
  const float q = options_.accelerationDensity, dt2 = dtS * dtS;
  pp_ += 2.0f * dtS * pv_ + dt2 * vv_ + q * dt2 * dtS / 3.0f;
  pv_ += dtS * vv_ + q * dt2 / 2.0f;
  vv_ += q * dtS;
}

void HandTrack::restart(const Vec3& placed, float deviationM) noexcept {
  started_ = true;
  pendingFrames_ = 0;
  takenThisFrame_ = true;
  missed_ = 0;
  sinceTakenS_ = 0;
  position_ = placed;
  lastTaken_ = placed;
  lastDeviationM_ = deviationM;
  velocity_ = Vec3::Zero();
  // Unknown velocity: a hand's typical speed, 1 m/s, as its deviation.
  pp_ = deviationM * deviationM;
  pv_ = 0;
  vv_ = 1.0f;
}

bool HandTrack::update(const Vec3& placed, float deviationM, Gate gate) noexcept {
  if (!placed.allFinite()) return false;
  if (!started_) {
    restart(placed, deviationM);
    return true;
  }
  // A hand moves no faster than maxSpeed from where it was last placed, that placement itself
  // known to within gateSigmas of its deviation: the fitted hand left hanging by the thigh (6 cm)
  // holds back a hand found rising in front of the belly no more than a hand's speed allows
  // (UTD-MHAD: without the placement's own deviation the track stayed at the thigh until it
  // restarted three frames later, the hand 35-45 cm off: doc/tuning.md).
  const float reach = options_.maxSpeedMps * sinceTakenS_ + options_.gateSigmas * lastDeviationM_;
  if (gate != Gate::None && (placed - lastTaken_).squaredNorm() > reach * reach) return false;
  // The innovation within gateSigmas of its own deviation: |y|^2 / S against the chi-square of
  // three degrees of freedom (S = P_pp + R on each axis).
  const float r = deviationM * deviationM, s = pp_ + r;
  const Vec3 innovation = placed - position_;
  const float bound = options_.gateSigmas * options_.gateSigmas * s;
  if (gate == Gate::SpeedAndInnovation && innovation.squaredNorm() > bound) return false;
  const float kp = pp_ / s, kv = pv_ / s;
  position_ += kp * innovation;
  velocity_ += kv * innovation;
  // P <- (I - K H) P, H = [1 0].
  const float pp = pp_, pv = pv_;
  pp_ = (1.0f - kp) * pp;
  pv_ = (1.0f - kp) * pv;
  vv_ -= kv * pv;
  lastTaken_ = placed;
  lastDeviationM_ = deviationM;
  sinceTakenS_ = 0;
  takenThisFrame_ = true;
  return true;
}


bool HandTrack::take(const Vec3& placed, float deviationM, Gate gate) noexcept {
  if (update(placed, deviationM, gate)) {
    pendingFrames_ = 0;
    return true;
  }
  // Not taken: the same hand placed elsewhere frame after frame (within a hand's move of where it
  // was placed the frame before) is where the hand is; the track starts again there.
  constexpr float kFrameS = 1.0f / 30.0f;  // the sensor's frame, and half as long again
  const float reach = options_.maxSpeedMps * kFrameS * 1.5f;
  if (pendingFrames_ > 0 && (placed - pending_).squaredNorm() <= reach * reach)
    ++pendingFrames_;
  else
    pendingFrames_ = 1;
  pending_ = placed;
  if (pendingFrames_ < options_.restartFrames) return false;
  restart(placed, deviationM);
  pendingFrames_ = 0;
  return true;
}

}  // namespace tandem::tracking
