#include "core/tracking/bent_legs.hpp"

#include <algorithm>
#include <cmath>

#include "core/tracking/sdk_joints.hpp"

namespace tandem::tracking {

namespace {

bool isArm(std::int8_t part) {
  for (const Part p : {Part::UpperArmL, Part::ForearmL, Part::UpperArmR, Part::ForearmR})
    if (part == static_cast<std::int8_t>(p)) return true;
  return false;
}

}  // namespace

int placeBentLegs(std::span<const Vec3> points, std::span<const std::int8_t> parts,
                  const BodyAxes& axes, float soles, const BodyModel& model,
                  std::array<Vec3, kJointCount>& joint) noexcept {
  const float h = model.stature;
  // The SDK's ankle above the sole: the model's (the foot's height at the ankle, Winter 0.039 H)
  // and the SDK's offset above it (sdk_joints.hpp).
  const float ankleHeight = 2.0f * model.footRadius - kSdkOffset[index(Joint::AnkleLeft)].up * h;
  const Vec3 mid = 0.5f * (joint[index(Joint::HipLeft)] + joint[index(Joint::HipRight)]);
  const float midLateral = axes.left.dot(mid);
  int placed = 0;
  for (const Joint hip : {Joint::HipLeft, Joint::HipRight}) {
    const std::size_t hj = index(hip);
    const float side = hip == Joint::HipLeft ? 1.0f : -1.0f;
    const Vec3& s = joint[hj];
    const float hipHeight = axes.up.dot(s), hipAhead = axes.forward.dot(s);
    const float legLength = model.thigh + model.shin + ankleHeight;
    if (hipHeight - soles > kBentLegShare * legLength) continue;
    const float kneeLow = hipHeight - kKneeUnderHip * model.thigh;
    const float kneeTop = hipHeight + 2.0f * model.thighRadius;
    auto onThisLeg = [&](const Vec3& p) { return side * (axes.left.dot(p) - midLateral) > 0; };
    // The knee: the leg's foremost point in its band.
    float front = -1e9f;
    Vec3 knee = Vec3::Zero();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec3& p = points[i];
      const float ph = axes.up.dot(p);
      if (ph > kneeTop || ph < kneeLow || !onThisLeg(p) || isArm(parts[i])) continue;
      const float a = axes.forward.dot(p);
      if (a > front) {
        front = a;
        knee = p;
      }
    }
    if (front - hipAhead < kBentKneeAheadM) continue;
    knee += knee.normalized() * model.thighRadius;
    // The lower shin's front (a band over the ankle, under the calf), its axis a shin's radius
    // behind; a shin with no points there hangs straight down from the knee.
    const float bandLow = soles + ankleHeight + 0.05f, bandHigh = bandLow + 0.15f;
    float shinFront = -1e9f;
    Vec3 ankleAt = knee;
    for (const Vec3& p : points) {
      const float ph = axes.up.dot(p);
      if (ph < bandLow || ph > bandHigh || !onThisLeg(p)) continue;
      const float a = axes.forward.dot(p);
      if (a > shinFront && a < axes.forward.dot(knee) + model.thighRadius) {
        shinFront = a;
        ankleAt = p + p.normalized() * model.shinRadius;
      }
    }
    Vec3 ankle = ankleAt + axes.up * (soles + ankleHeight - axes.up.dot(ankleAt));
    const std::size_t k = hj + 1, a = hj + 2, f = hj + 3;
    const float footLength = (joint[f] - joint[a]).norm();
    joint[k] = knee;
    joint[a] = ankle;
    // The foot forwards and 15 degrees down from the ankle, its length as the SDK's.
    joint[f] = ankle + (axes.forward * 0.966f - axes.up * 0.259f) * footLength;
    ++placed;
  }
  return placed;
}

}  // namespace tandem::tracking
