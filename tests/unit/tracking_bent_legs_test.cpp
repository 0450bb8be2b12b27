// A bent leg's knee and ankle from the depth (core/tracking/bent_legs.hpp): a seated person's
// thighs point at the sensor, the knee is the front of the thigh and the shin hangs from it to the
// soles; standing legs are left as fitted, and a hand held in front of the knees is not a knee.

#include <gtest/gtest.h>

#include <tuple>
#include <utility>
#include <vector>

#include "core/tracking/bent_legs.hpp"
#include "core/tracking/sdk_joints.hpp"
#include "tracking_hanging_legs.hpp"

namespace tandem::tracking {
namespace {

// The camera frame: x to the person's left (facing the sensor), y down, z away from the sensor.
const BodyAxes kAxes{Vec3(1, 0, 0), Vec3(0, -1, 0), Vec3(0, 0, -1)};
constexpr float kHipZ = 3.0f;
constexpr float kSoles = -0.5f;  // the floor, 0.5 m under the hips (height along up)

Vec3 at(float x, float height, float z) {
  return {x, -height, z};
}

struct Person {
  BodyModel model = bodyModelForStature(1.70f);
  std::array<Vec3, kJointCount> joint{};
  std::vector<Vec3> points;
  std::vector<std::int8_t> parts;

  // The hips 0.5 m over the floor; the legs hanging straight down from them, as a fit from a
  // standing pose draws them.
  Person() {
    for (Vec3& p : joint) p = at(0, 0.3f, kHipZ);
    test::hangBothLegs(joint, model, kHipZ, 0.08f);
  }
  void add(const Vec3& p, Part part = Part::ThighL) {
    points.push_back(p);
    parts.push_back(static_cast<std::int8_t>(part));
  }
  // A seated leg at x: the thigh level from the hip to the knee `ahead` in front of it (its top
  // and the knee's front seen), the shin straight down from the knee to the floor (its front).
  void seatedLeg(float x, float ahead) {
    const float kneeZ = kHipZ - ahead;
    for (float z = kHipZ; z > kneeZ; z -= 0.02f) add(at(x, model.thighRadius, z));
    add(at(x, 0, kneeZ - model.thighRadius));
    for (float h = -0.04f; h > kSoles; h -= 0.02f) add(at(x, h, kneeZ - model.shinRadius));
  }
  int place() { return placeBentLegs(points, parts, kAxes, kSoles, model, joint); }
  float ankleHeight() const {
    return 2.0f * model.footRadius - kSdkOffset[index(Joint::AnkleLeft)].up * model.stature;
  }
};

TEST(BentLegs, ASeatedPersonsKneeIsTheThighsFrontAndTheAnkleLiesUnderIt) {
  Person p;
  p.seatedLeg(0.09f, 0.35f);
  p.seatedLeg(-0.09f, 0.30f);
  EXPECT_EQ(p.place(), 2);
  for (const auto& [knee, x, ahead] :
       {std::tuple{Joint::KneeLeft, 0.09f, 0.35f}, std::tuple{Joint::KneeRight, -0.09f, 0.30f}}) {
    // The knee a thigh's radius behind the front along the view ray: at the thigh's end, level.
    const Vec3 k = p.joint[index(knee)];
    EXPECT_LT((k - at(x, 0, kHipZ - ahead)).norm(), 0.01f) << jointName(index(knee));
    // The ankle on the floor's SDK ankle height, on the shin's axis under the knee.
    const Vec3 a = p.joint[index(knee) + 1];
    EXPECT_LT((a - at(x, kSoles + p.ankleHeight(), kHipZ - ahead)).norm(), 0.015f)
        << jointName(index(knee) + 1);
    // The foot ahead of the ankle, towards the sensor.
    EXPECT_LT(p.joint[index(knee) + 2].z(), a.z() - 0.02f);
  }
}

TEST(BentLegs, StandingLegsAreLeftAsFitted) {
  Person p;
  // Legs straight down to the floor 0.9 m under the hips, their front a thigh's radius ahead.
  for (const float x : {0.09f, -0.09f})
    for (float h = 0; h > -0.9f; h -= 0.02f) p.add(at(x, h, kHipZ - p.model.thighRadius));
  const std::array<Vec3, kJointCount> before = p.joint;
  EXPECT_EQ(placeBentLegs(p.points, p.parts, kAxes, -0.9f, p.model, p.joint), 0);
  EXPECT_EQ(p.joint, before);
}

TEST(BentLegs, AHandInFrontOfTheKneesIsNotTakenForTheKnee) {
  for (const Part part : {Part::ForearmL, Part::ThighL}) {
    Person p;
    p.seatedLeg(0.09f, 0.30f);
    p.seatedLeg(-0.09f, 0.30f);
    // The left hand 15 cm in front of the left knee, a little under it.
    p.add(at(0.09f, -0.05f, kHipZ - 0.45f - p.model.thighRadius), part);
    p.place();
    const float kneeZ = p.joint[index(Joint::KneeLeft)].z();
    if (part == Part::ForearmL)
      EXPECT_NEAR(kneeZ, kHipZ - 0.30f, 0.01f) << "the forearm's points are not the leg's";
    else
      EXPECT_NEAR(kneeZ, kHipZ - 0.45f, 0.01f) << "the same point on the leg is its front";
  }
}

}  // namespace
}  // namespace tandem::tracking
