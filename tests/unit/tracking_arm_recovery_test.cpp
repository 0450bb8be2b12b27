// The arms' recovery (core/tracking/limb_search.hpp) on the virtual Kinect: an arm held out (to
// the side, bent forward, pushed towards the sensor) and then dropped to hanging between two
// frames leaves the model's arm where it was, or its forearm folded back up onto the upper arm;
// the hanging arm beside the thigh is no geodesic extremum, so the resting arm is tried as well,
// and the hands are found again within a third of a second.

#include <algorithm>

#include <gtest/gtest.h>

#include "tracking_scene.hpp"

namespace tandem::tracking {
namespace {

using namespace test;

constexpr double kRaiseS = 1.0, kDropS = 2.5;

// Standing, the right arm (or both) held in the given pose from kRaiseS, dropped at kDropS.
template <int Flex, int Abd, int Elbow, bool Both>
PoseParams heldThenDropped(double t) {
  PoseParams p;
  if (t >= kRaiseS && t < kDropS) {
    p.armR = ArmPose{Flex, Abd, 0, Elbow};
    if (Both) p.armL = p.armR;
  } else {
    p.armR.abd = p.armL.abd = 2;
  }
  return p;
}

// Of the wrists and hands over the 35 frames from a third of a second after the drop, the share
// within 10 cm of the truth.
double shareFoundAfterTheDrop(PoseOverTime::PoseAt pose) {
  Scene scene(std::make_shared<PoseOverTime>(pose, BodyShape{1.72f, 1.0f}), sensorAt(0));
  BodyTracker tracker = makeTracker();
  const auto dropFrame = static_cast<std::uint64_t>(kDropS * 30.0);
  std::size_t n = 0, near = 0;
  for (std::uint64_t k = 0; k < dropFrame + 45; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < dropFrame + 10) continue;
    for (const Joint j : {Joint::HandLeft, Joint::HandRight, Joint::WristLeft, Joint::WristRight}) {
      ++n;
      near += (s.position[index(j)] - scene.sensor->truth().sensor[index(j)]).norm() < 0.10f;
    }
  }
  return static_cast<double>(near) / static_cast<double>(n);
}

// Before the resting arm was tried, the forearm stayed folded back up to the shoulder (the hand
// about 60 cm off) for good, here and bent forward.
TEST(ArmRecovery, AnArmDroppedFromTheSideIsFoundAgain) {
  EXPECT_GE(shareFoundAfterTheDrop(heldThenDropped<10, 90, 5, false>), 0.9);
}

TEST(ArmRecovery, AnArmDroppedFromBentForwardIsFoundAgain) {
  EXPECT_GE(shareFoundAfterTheDrop(heldThenDropped<60, 30, 100, false>), 0.9);
}

TEST(ArmRecovery, ArmsDroppedFromAPushAreFoundAgain) {
  EXPECT_GE(shareFoundAfterTheDrop(heldThenDropped<90, 12, 5, true>), 0.9);
}

// Both upper arms swung forward towards the sensor and the forearms folded up in front of the chest
// (a bar curl done with the whole arm): seen from the front the upper arms hide behind the
// forearms, and the fit kept each elbow under its shoulder, as if the upper arm hung (15 % of these
// elbows within 10 cm). Of the elbows over the second after the arms reach the pose, the share
// within 10 cm of the truth.
double elbowsFoundSwungForward() {
  // From hanging at kRaiseS to the held pose a second and a half later, as a curl rises.
  auto pose = [](double t) {
    const auto s = static_cast<float>(std::clamp((t - kRaiseS) / 1.5, 0.0, 1.0));
    PoseParams p;
    p.armL = p.armR = ArmPose{55 * s, 8, 0, 10 + 110 * s};
    return p;
  };
  Scene scene(std::make_shared<PoseOverTime>(pose, BodyShape{1.72f, 1.0f}), sensorAt(0));
  BodyTracker tracker = makeTracker();
  std::size_t n = 0, near = 0;
  for (std::uint64_t k = 0; k < 105; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 75) continue;
    for (const Joint j : {Joint::ElbowLeft, Joint::ElbowRight}) {
      ++n;
      near += (s.position[index(j)] - scene.sensor->truth().sensor[index(j)]).norm() < 0.10f;
    }
  }
  return static_cast<double>(near) / static_cast<double>(n);
}

TEST(ArmRecovery, UpperArmsSwungTowardsTheSensorAreFound) {
  EXPECT_GE(elbowsFoundSwungForward(), 0.9);
}

// Both forearms held low and forward, the upper arms hanging (marching's start), seen by a sensor
// 45 degrees to the person's left: the left forearm stands in front of the hips, half its points
// under HipCenter, and its elbow is where the hanging model has it; the fit left the forearm
// hanging down from there (the wrist about 30 cm off, reported Tracked). Of the left wrist and
// hand over the second after the first one, the share within 10 cm of the truth.
double lowForearmFoundFromTheSide() {
  auto pose = [](double) {
    PoseParams p;
    p.armL = p.armR = ArmPose{0, 8, 0, 60};
    return p;
  };
  Scene scene(std::make_shared<PoseOverTime>(pose, BodyShape{1.81f, 1.13f}), sensorAt(45));
  BodyTracker tracker = makeTracker();
  std::size_t n = 0, near = 0;
  for (std::uint64_t k = 0; k < 60; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 30) continue;
    for (const Joint j : {Joint::WristLeft, Joint::HandLeft}) {
      ++n;
      near += (s.position[index(j)] - scene.sensor->truth().sensor[index(j)]).norm() < 0.10f;
    }
  }
  return static_cast<double>(near) / static_cast<double>(n);
}

TEST(ArmRecovery, AForearmLowInFrontOfTheHipsSeenFromTheSideIsFound) {
  EXPECT_GE(lowForearmFoundFromTheSide(), 0.9);
}

}  // namespace
}  // namespace tandem::tracking
