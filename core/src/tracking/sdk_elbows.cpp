#include "core/tracking/sdk_elbows.hpp"

namespace tandem::tracking {

void placeElbowsAsTheSdk(std::array<Vec3, kJointCount>& joint) noexcept {
  for (const auto [shoulder, elbow, wrist] :
       {std::array{Joint::ShoulderLeft, Joint::ElbowLeft, Joint::WristLeft},
        std::array{Joint::ShoulderRight, Joint::ElbowRight, Joint::WristRight}}) {
    const Vec3& s = joint[index(shoulder)];
    const Vec3& w = joint[index(wrist)];
    Vec3& e = joint[index(elbow)];
    const float upper = (e - s).norm(), lower = (w - e).norm();
    if (!(upper > 1e-3f && lower > 1e-3f)) continue;
    // Along the upper arm, so that the bend's direction is kept.
    const float moved = kSdkUpperArmShare * (upper + lower) - upper;
    e = s + (e - s) * ((upper + moved) / upper);
  }
}

}  // namespace tandem::tracking
