// The hands held away from the body placed on the depth (core/tracking/hand_finder.hpp): a person
// whose arms are 12 % longer than the body model's proportions say raises them forward and out;
// until the arm's length is learned (two seconds), the fitted hand stops short of the real one by
// the difference, and the far end of the forearm's points does not.

#include <algorithm>

#include <gtest/gtest.h>

#include "tracking_scene.hpp"

namespace tandem::tracking {
namespace {

using namespace test;

// Standing, then from a third of a second the arms raised forward and out over two thirds of a
// second.
PoseParams armsRaisedForwardAndOut(double t) {
  PoseParams p;
  const auto share = static_cast<float>(std::clamp((t - 0.33) / 0.67, 0.0, 1.0));
  p.armL = p.armR = ArmPose{50 * share, 2 + 38 * share, 0, 10};
  return p;
}

PoseParams standingArmsDown(double) {
  PoseParams p;
  p.armL.abd = p.armR.abd = 2;
  return p;
}

// The hands' mean distance from the truth over frames 35-55, the arms raised (before the arm's
// length is learned).
double meanHandError(PoseOverTime::PoseAt pose, bool findHands) {
  Scene scene(std::make_shared<PoseOverTime>(pose, BodyShape{1.72f, 1.0f, 1.12f}), sensorAt(0));
  TrackerConfig c;
  c.intrinsics = kinectV1Intrinsics();
  c.joints = JointDefinition::Model;
  c.hands.enabled = findHands;
  c.hands.track.enabled = false;  // the placement itself (hand_track.hpp smooths it over time)
  BodyTracker tracker = std::move(*BodyTracker::create(c));
  double sum = 0;
  int n = 0;
  for (std::uint64_t k = 0; k < 55; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 35) continue;
    for (const Joint j : {Joint::HandLeft, Joint::HandRight}) {
      sum += (s.position[index(j)] - scene.sensor->truth().sensor[index(j)]).norm();
      ++n;
    }
  }
  return sum / n;
}

TEST(HandFinder, ARaisedHandIsPlacedAtTheEndOfItsForearm) {
  // The fitted hands 9.2 cm off, the found ones 2.5 cm.
  EXPECT_GT(meanHandError(armsRaisedForwardAndOut, false), 0.07);
  EXPECT_LT(meanHandError(armsRaisedForwardAndOut, true), 0.04);
}

// A hanging hand is left to the fit: the same hands either way.
TEST(HandFinder, AHangingHandIsLeftToTheFit) {
  EXPECT_EQ(meanHandError(standingArmsDown, false), meanHandError(standingArmsDown, true));
}

}  // namespace
}  // namespace tandem::tracking
