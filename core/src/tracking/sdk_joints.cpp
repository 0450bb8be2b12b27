#include "core/tracking/sdk_joints.hpp"

#include <algorithm>

namespace tandem::tracking {

std::array<Vec3, kJointCount> sdkJoints(const std::array<Vec3, kJointCount>& joint,
                                        const BodyModel& model, const Vec3& left, const Vec3& up,
                                        const Vec3& forward) {
  std::array<Vec3, kJointCount> out = joint;
  const float h = model.stature;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const SdkOffset& o = kSdkOffset[j];
    const auto jj = static_cast<Joint>(j);
    const bool leftSide = jj == Joint::ShoulderLeft || jj == Joint::HipLeft;
    const float side = leftSide ? 1.0f : -1.0f;
    out[j] = joint[j] - h * (left * (side * o.outward) + up * o.up + forward * o.forward);
  }
  // The wrist nearer the hand, the foot nearer the ankle, along their limb.
  auto along = [&](Joint from, Joint to, float length, float modelLength) {
    const float k = modelLength > 1e-6f ? std::clamp(length * h / modelLength, 0.0f, 2.0f) : 1.0f;
    const Vec3& a = joint[index(from)];
    out[index(to)] = a + (joint[index(to)] - a) * k;
  };
  along(Joint::HandLeft, Joint::WristLeft, kSdkHandLength, model.hand);
  along(Joint::HandRight, Joint::WristRight, kSdkHandLength, model.hand);
  along(Joint::AnkleLeft, Joint::FootLeft, kSdkFootLength, model.foot);
  along(Joint::AnkleRight, Joint::FootRight, kSdkFootLength, model.foot);
  return out;
}

}  // namespace tandem::tracking
