// A leg folded up over its hip (core/tracking/folded_leg.hpp): an ankle more than the limit over
// its hip is folded, on either side, and a standing, seated or raised leg is not; a knee raised
// towards the sensor while standing is told from a seated person's knee ahead of the hip and from
// a hanging one; a leg hung again lies straight down from its hip.

#include <gtest/gtest.h>

#include <utility>

#include "core/tracking/body_tracker.hpp"
#include "core/tracking/folded_leg.hpp"
#include "tracking_hanging_legs.hpp"

namespace tandem::tracking {
namespace {

// The camera frame: x to the person's left (facing the sensor), y down, z away from the sensor.
const BodyAxes kAxes{Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1)};
constexpr float kHipZ = 3.0f;

Vec3 at(float x, float height, float z) {
  return {x, -height, z};
}

// A 1.70 m person standing, the hips at height 0, both legs hanging straight down to the soles.
struct Legs {
  BodyModel model = bodyModelForStature(1.70f);
  std::array<Vec3, kJointCount> joint{};
  float soles = -(model.thigh + model.shin + 2.0f * model.footRadius);
  Legs() {
    for (Vec3& p : joint) p = at(0, 0.3f, kHipZ);
    test::hangBothLegs(joint, model, kHipZ, model.foot);
  }
  // The leg's thigh level towards the sensor, its shin hanging from the knee.
  void raise(std::size_t hip) {
    const Vec3 h = joint[hip];
    joint[hip + 1] = h + Vec3(0, 0, -model.thigh);
    joint[hip + 2] = joint[hip + 1] + Vec3(0, model.shin, 0);
    joint[hip + 3] = joint[hip + 2] + Vec3(0, 0, -model.foot);
  }
};

TEST(FoldedLeg, AnAnkleOverItsHipIsAFoldedLegOnEitherSide) {
  const float limit = TrackerConfig{}.foldedLegM;
  for (const std::size_t leg : {std::size_t{0}, std::size_t{1}}) {
    const std::size_t hip = index(leg == 0 ? Joint::HipLeft : Joint::HipRight);
    Legs legs;
    EXPECT_EQ(legsFoldedUp(legs.joint, kAxes.up, limit), (std::array<bool, 2>{}));
    // Raised level, the shin hanging; then the shin pointing a little up (the virtual marching's
    // fit: its ankle 0.10 m over the hip).
    legs.raise(hip);
    EXPECT_EQ(legsFoldedUp(legs.joint, kAxes.up, limit), (std::array<bool, 2>{}));
    legs.joint[hip + 2] = legs.joint[hip + 1] + at(0, 0.10f, -0.4f);
    EXPECT_EQ(legsFoldedUp(legs.joint, kAxes.up, limit), (std::array<bool, 2>{}));
    // Folded up into the torso: the ankle 0.4 m over the hip.
    legs.joint[hip + 2] = legs.joint[hip] + at(-0.1f, 0.4f, -0.1f);
    std::array<bool, 2> folded{};
    folded[leg] = true;
    EXPECT_EQ(legsFoldedUp(legs.joint, kAxes.up, limit), folded) << "leg " << leg;
  }
}

TEST(FoldedLeg, AKneeRaisedWhileStandingIsToldFromASeatedOneAndAHangingOne) {
  for (const std::size_t leg : {std::size_t{0}, std::size_t{1}}) {
    const std::size_t hip = index(leg == 0 ? Joint::HipLeft : Joint::HipRight);
    Legs legs;
    EXPECT_FALSE(kneeRaisedStanding(legs.joint, kAxes, legs.soles, legs.model, leg));
    legs.raise(hip);
    EXPECT_TRUE(kneeRaisedStanding(legs.joint, kAxes, legs.soles, legs.model, leg));
    // Lifted 20 degrees only: the knee 0.34 of a thigh ahead.
    legs.joint[hip + 1] =
        legs.joint[hip] + at(0, -0.94f * legs.model.thigh, -0.34f * legs.model.thigh);
    EXPECT_FALSE(kneeRaisedStanding(legs.joint, kAxes, legs.soles, legs.model, leg));
    // Seated: the same level thigh, the hips a shin's length over the floor.
    legs.raise(hip);
    const float seatedSoles = -(legs.model.shin + 2.0f * legs.model.footRadius);
    EXPECT_FALSE(kneeRaisedStanding(legs.joint, kAxes, seatedSoles, legs.model, leg));
  }
}

TEST(FoldedLeg, AHungLegLiesStraightDownFromItsHipWithTheModelsLengths) {
  Legs legs;
  BodyPose pose;
  pose.joint = legs.joint;
  const std::size_t hip = index(Joint::HipRight);
  pose.joint[hip + 2] = pose.joint[hip] + at(-0.1f, 0.4f, -0.1f);  // folded up
  hangLeg(pose, legs.model, 1);
  for (std::size_t j = hip + 1; j <= hip + 2; ++j)
    EXPECT_LT((pose.joint[j] - legs.joint[j]).norm(), 1e-5f) << jointName(j);
  // The foot forwards, 15 degrees down.
  const Vec3 foot = pose.joint[hip + 3] - pose.joint[hip + 2];
  EXPECT_NEAR(foot.norm(), legs.model.foot, 1e-5f);
  EXPECT_NEAR(foot.normalized().dot(at(0, -0.259f, -0.966f).normalized()), 1.0f, 1e-4f);
  EXPECT_EQ(pose.localDir[hip + 1], Vec3(0, -1, 0));
  EXPECT_EQ(pose.localDir[hip + 2], Vec3(0, -1, 0));
  // The other leg as it was.
  for (std::size_t j = index(Joint::KneeLeft); j <= index(Joint::FootLeft); ++j)
    EXPECT_EQ(pose.joint[j], legs.joint[j]) << jointName(j);
}

}  // namespace
}  // namespace tandem::tracking
