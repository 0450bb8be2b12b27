// One hand held as a track (core/tracking/hand_track.hpp): a hand moving at constant velocity is
// followed without steady-state lag and its placements' noise damped; two placements taking turns
// from frame to frame (the fitted hand on the chest, the found one in front of it) do not make
// the track take turns; a placement farther than a hand moves in the time is not taken, and the
// track starts again on the placements after restartFrames without one; a hand no placement is
// taken for slows down instead of flying on at its last speed; a hand's move is measured from
// the last placement give or take that placement's own deviation.

#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "core/tracking/hand_track.hpp"

namespace tandem::tracking {
namespace {

constexpr float kDt = 1.0f / 30.0f;

// Uniform in +-amplitude on each axis.
struct Noise {
  std::uint32_t seed = 11;
  Vec3 operator()(float amplitude) {
    auto u = [&] {
      seed = seed * 1664525u + 1013904223u;
      return 2.0f * amplitude * (static_cast<float>(seed >> 8) / 16777216.0f - 0.5f);
    };
    const float x = u(), y = u(), z = u();
    return {x, y, z};
  }
};

// The frame-to-frame noise of a series: the RMS deviation from the midpoint of its neighbours.
double frameNoise(const std::vector<Vec3>& p) {
  double sum = 0;
  for (std::size_t k = 1; k + 1 < p.size(); ++k)
    sum += (2.0 / 3.0) * static_cast<double>((p[k] - 0.5f * (p[k - 1] + p[k + 1])).squaredNorm());
  return std::sqrt(sum / static_cast<double>(p.size() - 2));
}

TEST(HandTrack, FollowsConstantVelocityAndDampsTheNoise) {
  HandTrack track;
  Noise noise;
  const Vec3 start(0.2f, 1.0f, 2.5f), velocity(0.9f, -0.3f, 0.4f);  // 1 m/s
  std::vector<Vec3> placed, tracked;
  double lag = 0;
  for (int k = 0; k < 120; ++k) {
    const Vec3 truth = start + velocity * (static_cast<float>(k) * kDt);
    const Vec3 z = truth + noise(0.03f);
    track.predict(kDt);
    EXPECT_TRUE(track.update(z, 0.03f)) << k;
    track.endFrame();
    if (k < 30) continue;
    placed.push_back(z);
    tracked.push_back(track.position());
    lag += static_cast<double>((track.position() - truth).dot(velocity.normalized()));
  }
  EXPECT_LT(frameNoise(tracked), 0.6 * frameNoise(placed));
  EXPECT_LT(std::fabs(lag / static_cast<double>(tracked.size())), 0.005);  // no steady lag
}

TEST(HandTrack, PlacementsTakingTurnsDoNotMakeTheTrackTakeTurns) {
  // A still hand 20 cm in front of the chest, found there in two frames of three (deviation
  // 3 cm); the third frame's placement the fitted hand on the chest (deviation 6 cm).
  HandTrack track;
  const Vec3 found(0.0f, 1.2f, 2.0f), fitted(0.0f, 1.2f, 2.2f);
  std::vector<Vec3> placed, tracked;
  for (int k = 0; k < 90; ++k) {
    const bool onChest = k % 3 == 2;
    track.predict(kDt);
    track.take(onChest ? fitted : found, onChest ? 0.06f : 0.03f);
    track.endFrame();
    if (k < 30) continue;
    placed.push_back(onChest ? fitted : found);
    tracked.push_back(track.position());
    EXPECT_LT((track.position() - found).norm(), 0.08f) << k;  // drawn a third of the way back
  }
  EXPECT_GT(frameNoise(placed), 0.08);
  EXPECT_LT(frameNoise(tracked), 0.3 * frameNoise(placed));
}

TEST(HandTrack, AJumpIsNotTakenUntilItLasts) {
  HandTrackOptions o;
  HandTrack track(o);
  const Vec3 here(0.0f, 1.0f, 2.5f), there(0.6f, 1.0f, 2.5f);  // 60 cm: 18 m/s in one frame
  for (int k = 0; k < 30; ++k) {
    track.predict(kDt);
    track.update(here, 0.03f);
    track.endFrame();
  }
  for (int k = 0; k < o.restartFrames; ++k) {
    track.predict(kDt);
    const bool taken = track.take(there, 0.03f);
    track.endFrame();
    if (k + 1 < o.restartFrames) {
      EXPECT_FALSE(taken) << k;
      EXPECT_LT((track.position() - here).norm(), 0.01f) << k;
    } else {
      EXPECT_TRUE(taken);  // it lasted: the track starts again there
      EXPECT_LT((track.position() - there).norm(), 1e-6f);
    }
  }
}

// The fit and the depth taking turns placing one hand 55 cm apart (hand_finder.cpp), further than
// a frame's move beyond the fitted hand's deviation: the fitted hand taken with update() leaves
// the depth's placements pending, and after restartFrames of them the track starts again on the
// depth's.
TEST(HandTrack, AFittedHandTakenBetweenLeavesTheDepthsPlacementPending) {
  HandTrackOptions o;
  HandTrack track(o);
  const Vec3 fitted(0.0f, 1.0f, 2.5f), depth(0.55f, 1.0f, 2.5f);
  for (int k = 0; k < 30; ++k) {
    track.predict(kDt);
    track.update(fitted, 0.06f);
    track.endFrame();
  }
  for (int k = 0; k < o.restartFrames; ++k) {
    track.predict(kDt);
    const bool taken = track.take(depth, 0.03f, HandTrack::Gate::Speed);
    track.endFrame();
    EXPECT_EQ(taken, k + 1 == o.restartFrames) << k;
    if (taken) break;
    track.predict(kDt);
    EXPECT_TRUE(track.update(fitted, 0.06f)) << k;
    track.endFrame();
  }
  EXPECT_LT((track.position() - depth).norm(), 1e-6f);
}

// A hand followed at 3 m/s, then unseen (no placement taken) until the track is lost: the first
// unseen frame it goes on at its speed, each one after at unseenSpeedKept of the last frame's, so
// it stays within two frames' moves of the last seen hand; at constant velocity (1) it goes on a
// frame's move each frame.
TEST(HandTrack, AnUnseenHandSlowsDown) {
  auto travelledUnseen = [](const HandTrackOptions& o) {
    HandTrack track(o);
    const Vec3 start(0.2f, 1.0f, 2.5f), velocity(3.0f, 0.0f, 0.0f);
    for (int k = 0; k < 30; ++k) {
      track.predict(kDt);
      EXPECT_TRUE(track.update(start + velocity * (static_cast<float>(k) * kDt), 0.03f)) << k;
      track.endFrame();
    }
    const Vec3 lastSeen = track.position();
    for (int k = 0; k < o.restartFrames; ++k) {
      track.predict(kDt);
      track.endFrame();
    }
    EXPECT_TRUE(track.lost());
    return (track.position() - lastSeen).norm();
  };
  constexpr float kStepM = 3.0f * kDt;  // a frame's move at 3 m/s
  HandTrackOptions constantVelocity;
  constantVelocity.unseenSpeedKept = 1.0f;
  const float slowed = travelledUnseen({}), flying = travelledUnseen(constantVelocity);
  EXPECT_NEAR(flying, 3.0f * kStepM, 0.02f);
  EXPECT_LT(slowed, 1.9f * kStepM);  // 1 + 0.5 + 0.25 frames' moves
  EXPECT_GT(slowed, 1.2f * kStepM);
}

// The hand held at the thigh by the fitted hand (6 cm deviation), then found on the depth 35 cm
// higher in the next frame, further than a frame's move at maxSpeed (25 cm) but within it beyond
// the fitted hand's own deviation (3.37 of them, 20 cm): taken. 50 cm off it is not; after a
// depth placement (3 cm: 10 cm beyond the move) 30 cm off is taken, 40 cm not.
TEST(HandTrack, AHandsMoveCountsFromTheLastPlacementGiveOrTakeItsDeviation) {
  auto takenAfter = [](float lastDeviationM, float offM) {
    HandTrack track;
    const Vec3 thigh(0.2f, -0.1f, 2.5f);
    for (int k = 0; k < 30; ++k) {
      track.predict(kDt);
      EXPECT_TRUE(track.update(thigh, lastDeviationM)) << k;
      track.endFrame();
    }
    track.predict(kDt);
    return track.update(thigh + Vec3(0, offM, 0), 0.03f, HandTrack::Gate::Speed);
  };
  EXPECT_TRUE(takenAfter(0.06f, 0.35f));
  EXPECT_FALSE(takenAfter(0.06f, 0.50f));
  EXPECT_FALSE(takenAfter(0.03f, 0.40f));
  EXPECT_TRUE(takenAfter(0.03f, 0.30f));
}

}  // namespace
}  // namespace tandem::tracking
