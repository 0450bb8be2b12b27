// The hand held in front of the torso, found on the depth (core/tracking/hand_finder.hpp,
// front_hand.cpp): a person brings both forearms up in front of the chest, elbows bent (a push's
// start, a guard, a catch), turned in towards each other. The fit loses the forearms (its hands
// half a metre off); the points in front of the torso end at the hands.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tracking_scene.hpp"

namespace tandem::tracking {
namespace {

using namespace test;

// Standing, then from a third of a second the forearms brought up in front of the chest over two
// thirds of a second: upper arms 60 degrees forward, turned 40 degrees in, elbows bent 90 degrees.
PoseParams forearmsInFront(double t) {
  PoseParams p;
  const auto share = static_cast<float>(std::clamp((t - 0.33) / 0.67, 0.0, 1.0));
  p.armL = p.armR = ArmPose{60 * share, 8, -40 * share, 10 + 80 * share};
  return p;
}

PoseParams standingArmsDown(double) {
  PoseParams p;
  p.armL.abd = p.armR.abd = 2;
  return p;
}

// The hands' mean distance from the truth over frames 35-60 (the forearms up from frame 30).
double meanHandError(PoseOverTime::PoseAt pose, bool inFront, bool asTracks = false) {
  Scene scene(std::make_shared<PoseOverTime>(pose, BodyShape{}), sensorAt(0));
  TrackerConfig c;
  c.intrinsics = kinectV1Intrinsics();
  c.joints = JointDefinition::Model;
  c.hands.inFront = inFront;
  c.hands.track.enabled = asTracks;
  BodyTracker tracker = std::move(*BodyTracker::create(c));
  double sum = 0;
  int n = 0;
  for (std::uint64_t k = 0; k < 60; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 35) continue;
    for (const Joint j : {Joint::HandLeft, Joint::HandRight}) {
      sum += (s.position[index(j)] - scene.sensor->truth().sensor[index(j)]).norm();
      ++n;
    }
  }
  return sum / n;
}

// The fitted hands were 53 cm off, the found ones 24 cm. The fit now follows these forearms too,
// their points a line in front of the chest (limb_search.hpp): the fitted hands 15 cm off, the
// found ones 16 cm.
TEST(FrontHand, AHandInFrontOfTheTorsoIsFoundThere) {
  EXPECT_LT(meanHandError(forearmsInFront, false), 0.2);
  EXPECT_LT(meanHandError(forearmsInFront, true), 0.2);
}

// Held as tracks (hand_track.hpp), the found hands are taken and stay in front (15 cm off; the
// fitted ones as tracks 9 cm).
TEST(FrontHand, TheFoundHandIsTakenByTheTrack) {
  EXPECT_LT(meanHandError(forearmsInFront, true, true), 0.2);
}

// The virtual Kinect's brush knee, the 1.92 m person turned 40 degrees to their right: the chest
// twists over the hips as one hand pushes out across the body and the other brushes past the knee.
// The fitted torso faces the sensor within 10 degrees there while the shoulders' line is turned
// 48; the torso's own depth shows the turn, so neither arm takes the pushed hand, standing out in
// front of the chest on the other arm's side, for its own (with the fitted torso's facing alone
// the hands lay 10.8 cm off on the mean, 4.2 cm without a front hand).
// The hands' mean distance from the truth over one cycle, with and without the front hand.
double brushKneeHandError(bool inFront) {
  PersonVariation person = PersonVariation::fromSeed(37);
  person.shape.stature = 1.92f;
  person.shape.breadth = 1.22f;
  auto performance = std::make_shared<Performance>(exerciseClip(Exercise::BrushKnee, false), person);
  const auto frames = static_cast<std::uint64_t>(std::llround(performance->cycleWallSeconds() * 30));
  Scene scene(performance, sensorAt(-40.0f));
  TrackerConfig c;
  c.intrinsics = kinectV1Intrinsics();
  c.joints = JointDefinition::Model;
  c.hands.inFront = inFront;
  BodyTracker tracker = std::move(*BodyTracker::create(c));
  double sum = 0;
  int n = 0;
  for (std::uint64_t k = 0; k < frames; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    for (const Joint j : {Joint::HandLeft, Joint::HandRight}) {
      sum += (s.position[index(j)] - scene.sensor->truth().sensor[index(j)]).norm();
      ++n;
    }
  }
  return sum / n;
}

TEST(FrontHand, ATurnedTorsoGetsNoFrontHand) {
  EXPECT_LT(brushKneeHandError(true), brushKneeHandError(false) + 0.005);
}

// The right hand brought up to be held forward at shoulder height, the arm pointing at the sensor
// (a catch, a shot's start): upper arm 40 degrees forward, elbow bent 100 degrees. Seen end-on,
// the arm is a blob in front of the shoulder; the hand is its front, not the far end of a forearm
// fitted down it (before: the right hand 14.2 cm off, none of the frames within 10 cm; 1.9 cm).
PoseParams armAtTheSensor(double t) {
  PoseParams p;
  const auto share = static_cast<float>(std::clamp((t - 0.33) / 0.67, 0.0, 1.0));
  p.armL.abd = 2;
  p.armR = ArmPose{40 * share, 8, 0, 10 + 90 * share};
  return p;
}

// The right hand's mean distance from the truth and the share of frames within 10 cm, frames 35-60.
struct HandFigures {
  double meanM = 0, within10 = 0;
};
HandFigures rightHandAtTheSensor() {
  Scene scene(std::make_shared<PoseOverTime>(armAtTheSensor, BodyShape{}), sensorAt(0));
  TrackerConfig c;
  c.intrinsics = kinectV1Intrinsics();
  c.joints = JointDefinition::Model;
  BodyTracker tracker = std::move(*BodyTracker::create(c));
  HandFigures f;
  int n = 0;
  for (std::uint64_t k = 0; k < 60; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 35) continue;
    const std::size_t h = index(Joint::HandRight);
    const double e = (s.position[h] - scene.sensor->truth().sensor[h]).norm();
    f.meanM += e;
    f.within10 += e < 0.10 ? 1 : 0;
    ++n;
  }
  f.meanM /= n;
  f.within10 /= n;
  return f;
}

TEST(FrontHand, AnArmPointingAtTheSensorHasItsHandAtTheFront) {
  const HandFigures f = rightHandAtTheSensor();
  EXPECT_LT(f.meanM, 0.08);
  EXPECT_GT(f.within10, 0.8);
}

// Forearms held forward and down at the waist, the upper arms hanging (a jog's, a walk's swing):
// the layer in front of the torso reaches under the hips for such hands (front_hand.cpp,
// kBelowHipsM), and takes them where they are, not the thighs' front below (here the fit follows
// the forearms: the hands 0.7 cm off either way).
PoseParams forearmsForwardAtTheWaist(double t) {
  PoseParams p;
  const auto share = static_cast<float>(std::clamp((t - 0.33) / 0.67, 0.0, 1.0));
  p.armL = p.armR = ArmPose{5, 8, 0, 10 + 50 * share};
  return p;
}

TEST(FrontHand, HandsHeldForwardAtTheWaistStayOnTheForearms) {
  const double fitted = meanHandError(forearmsForwardAtTheWaist, false, true);
  const double found = meanHandError(forearmsForwardAtTheWaist, true, true);
  EXPECT_LT(found, fitted + 0.005);
  EXPECT_LT(found, 0.03);
}

// Hands hanging beside the thighs lie in no layer in front of the torso: the same hands either way.
TEST(FrontHand, HangingHandsAreNotMoved) {
  EXPECT_EQ(meanHandError(standingArmsDown, false), meanHandError(standingArmsDown, true));
}

// Forearms brought forward and in across the belly, the upper arms hanging (a clap low, a jog's
// swing turned in): the hands lie closer to the torso's front than the layer an arm held out needs
// (18 cm), and the fit leaves the arms hanging (the hands 16 cm off). Where the fitted hand hangs
// the layer is looked for 5 cm out (front_hand.cpp, kLeftBehindInFrontM): the hands 11 cm off
// (16 cm with the layer at 18 cm only).
PoseParams forearmsAcrossTheBelly(double t) {
  PoseParams p;
  const auto share = static_cast<float>(std::clamp((t - 0.33) / 0.67, 0.0, 1.0));
  p.armL = p.armR = ArmPose{0, 8, -60 * share, 10 + 70 * share};
  return p;
}

TEST(FrontHand, ForearmsCloseAcrossTheBellyAreFound) {
  const double fitted = meanHandError(forearmsAcrossTheBelly, false, true);
  const double found = meanHandError(forearmsAcrossTheBelly, true, true);
  EXPECT_GT(fitted, 0.12);
  EXPECT_LT(found, 0.8 * fitted);
}

}  // namespace
}  // namespace tandem::tracking
