// Where the Kinect SDK puts its joints against the body model's (core/tracking/sdk_joints.hpp):
// on a standing model, the SDK's shoulders lie about 0.064 H under ShoulderCenter (the model's
// 0.012 H), its wrist-to-hand and ankle-to-foot lengths are the SDK's, its ankle higher and
// nearer the sensor, the sides mirror each other, and the limbs' other joints stay where they
// were fitted.

#include <gtest/gtest.h>

#include "core/tracking/sdk_joints.hpp"

namespace tandem::tracking {
namespace {

TEST(SdkJoints, TheSdksConventionsOnAStandingModel) {
  const BodyModel m = bodyModelForStature(1.70f);
  const Vec3 left(1, 0, 0), up(0, -1, 0), fwd = left.cross(up);  // camera frame, facing it
  std::array<Vec3, kJointCount> j = zeroJoints();
  const Vec3 hc(0, 0, 2.8f);
  auto at = [&](Joint k) -> Vec3& { return j[index(k)]; };
  at(Joint::HipCenter) = hc;
  at(Joint::ShoulderCenter) = hc + up * (m.spineLower + m.spineUpper);
  at(Joint::ShoulderLeft) = at(Joint::ShoulderCenter) + left * m.shoulderHalf - up * m.shoulderDrop;
  at(Joint::ShoulderRight) =
      at(Joint::ShoulderCenter) - left * m.shoulderHalf - up * m.shoulderDrop;
  at(Joint::WristLeft) = at(Joint::ShoulderLeft) - up * (m.upperArm + m.forearm);
  at(Joint::HandLeft) = at(Joint::WristLeft) - up * m.hand;
  at(Joint::ElbowLeft) = at(Joint::ShoulderLeft) - up * m.upperArm;
  at(Joint::AnkleRight) = hc - up * 0.5f;
  at(Joint::FootRight) = at(Joint::AnkleRight) + fwd * m.foot;
  const auto sdk = sdkJoints(j, m, left, up, fwd);
  auto s = [&](Joint k) { return sdk[index(k)]; };
  const float drop = (s(Joint::ShoulderCenter) - s(Joint::ShoulderLeft)).dot(up) / m.stature;
  EXPECT_NEAR(drop, 0.064f, 0.01f);
  // Mirror images: the same drop and distance from the midline on both sides.
  EXPECT_NEAR((s(Joint::ShoulderLeft) - s(Joint::ShoulderRight)).dot(up), 0.0f, 1e-5f);
  EXPECT_NEAR((s(Joint::ShoulderLeft) - s(Joint::ShoulderCenter)).dot(left),
              (s(Joint::ShoulderCenter) - s(Joint::ShoulderRight)).dot(left), 1e-5f);
  EXPECT_NEAR((s(Joint::HandLeft) - s(Joint::WristLeft)).norm(), kSdkHandLength * m.stature, 1e-4f);
  // The foot joint lies the SDK's foot length from the fitted ankle, along the foot; the SDK's
  // ankle itself higher and nearer the sensor than the shin's axis.
  EXPECT_NEAR((s(Joint::FootRight) - at(Joint::AnkleRight)).norm(), kSdkFootLength * m.stature,
              1e-4f);
  EXPECT_NEAR((s(Joint::AnkleRight) - at(Joint::AnkleRight)).dot(up) / m.stature, 0.018f, 0.002f);
  EXPECT_NEAR((s(Joint::AnkleRight) - at(Joint::AnkleRight)).dot(fwd) / m.stature, 0.0175f,
              0.002f);
  EXPECT_EQ(s(Joint::HandLeft), at(Joint::HandLeft));
  EXPECT_EQ(s(Joint::ElbowLeft), at(Joint::ElbowLeft));
}

}  // namespace
}  // namespace tandem::tracking
