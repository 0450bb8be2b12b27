#include "core/feature_noise.hpp"

#include <algorithm>
#include <cmath>

namespace tandem {
namespace {

// Typical limb lengths (metres) of the Kinect v1 skeleton for a 1.75 m adult, by child joint;
// the hip entries are the pelvis width (HipLeft to HipRight, see features.hpp).
constexpr JointCosts kTypicalLength = {
    0.0f,                        // HipCenter
    0.10f, 0.30f, 0.16f,         // Spine, ShoulderCenter, Head
    0.17f, 0.28f, 0.25f, 0.08f,  // left collarbone, upper arm, forearm, hand
    0.17f, 0.28f, 0.25f, 0.08f,  // right
    0.22f, 0.42f, 0.40f, 0.12f,  // pelvis, left thigh, shin, foot
    0.22f, 0.42f, 0.40f, 0.12f,  // pelvis, right
};
constexpr float kTypicalJitterM = 0.004f;

}  // namespace

FeatureNoise typicalFeatureNoise() noexcept {
  FeatureNoise n;
  for (std::size_t i = 1; i < kJointCount; ++i)
    n.sigma[i] = 2.0f * kTypicalJitterM / kTypicalLength[i];
  return n;
}

FeatureNoise measureFeatureNoise(std::span<const Skeleton> still) noexcept {
  const FeatureNoise typical = typicalFeatureNoise();
  FeatureNoise out = typical;
  JointDirections f = zeroJoints(), previous = zeroJoints();
  JointWeights w{};
  std::array<Vec3, kJointCount> sum = zeroJoints();
  std::array<double, kJointCount> sq{};
  std::array<int, kJointCount> n{};
  // Fixed storage (no allocation: the frame loop measures at the start of a session); the
  // lengths' median is taken over the first kNoiseLengthSamples Tracked frames.
  std::array<std::array<float, kNoiseLengthSamples>, kJointCount> lengths;
  std::array<std::size_t, kJointCount> kept{};
  for (std::size_t k = 0; k < still.size(); ++k) {
    productFeatures(still[k], f, w, k ? &previous : nullptr);
    previous = f;
    for (std::size_t i = 1; i < kJointCount; ++i) {
      if (w[i] < 1.0f && i != index(Joint::HipRight)) continue;
      if (i == index(Joint::HipRight) && w[index(Joint::HipLeft)] < 1.0f) continue;
      const bool pelvis = i == index(Joint::HipLeft) || i == index(Joint::HipRight);
      const std::size_t from =
          pelvis ? index(Joint::HipLeft) : static_cast<std::size_t>(parentOf(i));
      const std::size_t to = pelvis ? index(Joint::HipRight) : i;
      if (kept[i] < kNoiseLengthSamples)
        lengths[i][kept[i]++] = (still[k][to] - still[k][from]).norm();
      sum[i] += f[i];
      sq[i] += f[i].squaredNorm();
      ++n[i];
    }
  }
  for (std::size_t i = 1; i < kJointCount; ++i) {
    if (n[i] < 10) continue;
    const auto first = lengths[i].begin();
    const auto mid = first + static_cast<std::ptrdiff_t>(kept[i] / 2);
    std::nth_element(first, mid, first + static_cast<std::ptrdiff_t>(kept[i]));
    out.length[i] = *mid;
    const double m = n[i];
    const double var = std::max(0.0, sq[i] / m - (sum[i].cast<double>() / m).squaredNorm());
    const float s = static_cast<float>(std::sqrt(var));
    out.sigma[i] = std::clamp(s, 0.25f * typical.sigma[i], 4.0f * typical.sigma[i]);
  }
  return out;
}

JointCosts deadZone(const FeatureNoise& user, const FeatureNoise& expert, float sigmas) noexcept {
  JointCosts tau{};
  for (std::size_t i = 1; i < kJointCount; ++i) {
    tau[i] = sigmas * std::hypot(user.sigma[i], expert.sigma[i]);
  }
  return tau;
}

}  // namespace tandem
