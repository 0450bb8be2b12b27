// The elbows as the Kinect SDK places them (core/tracking/sdk_elbows.hpp): further down the upper
// arm, kSdkUpperArmShare of the arm's length from the shoulder, the upper arm's direction kept.

#include <gtest/gtest.h>

#include "core/tracking/sdk_elbows.hpp"

namespace tandem::tracking {
namespace {

TEST(SdkElbows, TheUpperArmTakesTheSdksShareOfTheArmInItsOwnDirection) {
  std::array<Vec3, kJointCount> joint{};
  for (Vec3& p : joint) p = Vec3(0.3f, 0.2f, 2.5f);
  // Left: straight down, 0.25 + 0.26 m. Right: the forearm bent forward at the elbow.
  const Vec3 sl(0.2f, 0.4f, 2.5f), sr(-0.2f, 0.4f, 2.5f);
  joint[index(Joint::ShoulderLeft)] = sl;
  joint[index(Joint::ElbowLeft)] = sl + Vec3(0, -0.25f, 0);
  joint[index(Joint::WristLeft)] = sl + Vec3(0, -0.51f, 0);
  const Vec3 upperDir = Vec3(0.2f, -1.0f, -0.1f).normalized();
  const Vec3 er = sr + upperDir * 0.24f;
  joint[index(Joint::ShoulderRight)] = sr;
  joint[index(Joint::ElbowRight)] = er;
  joint[index(Joint::WristRight)] = er + Vec3(0, 0, -0.26f);
  const std::array<Vec3, kJointCount> before = joint;
  placeElbowsAsTheSdk(joint);

  const Vec3 el = joint[index(Joint::ElbowLeft)];
  EXPECT_NEAR((el - sl).norm(), kSdkUpperArmShare * 0.51f, 1e-4f);
  EXPECT_NEAR((el - sl).normalized().dot(Vec3(0, -1, 0)), 1.0f, 1e-5f);

  const Vec3 e = joint[index(Joint::ElbowRight)];
  EXPECT_NEAR((e - sr).norm(), kSdkUpperArmShare * (0.24f + 0.26f), 1e-4f);
  EXPECT_NEAR((e - sr).normalized().dot(upperDir), 1.0f, 1e-5f);

  // Nothing else moves.
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (j == index(Joint::ElbowLeft) || j == index(Joint::ElbowRight)) continue;
    EXPECT_EQ(joint[j], before[j]) << jointName(j);
  }
}

}  // namespace
}  // namespace tandem::tracking
