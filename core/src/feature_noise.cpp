#include "core/feature_noise.hpp"

#include <algorithm>
#include <cmath>

#include "core/base/statistics.hpp"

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

// The RMS deviation from their mean of a window's still directions (feature_noise.hpp): the
// window less the frames at its end that lie further from its component-wise median direction
// than noise could take them. scratch holds at least d.size() floats.
float stillSpread(std::span<const Vec3> d, std::span<float> scratch, float typicalSigma) noexcept {
  const std::size_t n = d.size();
  const std::span<float> v = scratch.first(n);
  Vec3 centre;
  for (int c = 0; c < 3; ++c) {
    for (std::size_t k = 0; k < n; ++k) v[k] = d[k][c];
    centre[c] = median(v);
  }
  for (std::size_t k = 0; k < n; ++k) v[k] = (d[k] - centre).norm();
  // The deviation of a noisy direction from its true one is near enough 2-D Gaussian and its
  // norm Rayleigh: median sigma_axis sqrt(2 ln 2), RMS sigma_axis sqrt(2).
  const float robustRms = median(v) * std::sqrt(2.0f) / std::sqrt(2.0f * std::log(2.0f));
  const float limit = kMotionSigmas * std::max(robustRms, typicalSigma);
  std::size_t last = n;
  while (last > 0 && (d[last - 1] - centre).norm() > limit) --last;
  if (last < kMinNoiseSamples) last = n;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double sq = 0;
  for (std::size_t k = 0; k < last; ++k) {
    sum += d[k].cast<double>();
    sq += d[k].cast<double>().squaredNorm();
  }
  const double m = static_cast<double>(last);
  const float spread =
      static_cast<float>(std::sqrt(std::max(0.0, sq / m - (sum / m).squaredNorm())));
  // Movement, not noise, where the spread is far beyond the frame-to-frame jitter.
  double step = 0;
  for (std::size_t k = 1; k < last; ++k) step += double((d[k] - d[k - 1]).squaredNorm());
  const float jitter =
      last > 1 ? static_cast<float>(std::sqrt(step / double(last - 1) / 2.0)) : spread;
  return spread > kMovementSpreadRatio * jitter ? std::min(spread, typicalSigma) : spread;
}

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
  // Fixed storage (no allocation: the frame loop measures at the start of a session): per
  // feature its direction and limb length in the first kNoiseLengthSamples Tracked frames.
  std::array<std::array<Vec3, kNoiseLengthSamples>, kJointCount> dirs;
  std::array<std::array<float, kNoiseLengthSamples>, kJointCount> lengths;
  std::array<std::size_t, kJointCount> kept{};
  for (std::size_t k = 0; k < still.size(); ++k) {
    productFeatures(still[k], f, w, k ? &previous : nullptr);
    previous = f;
    for (std::size_t i = 1; i < kJointCount; ++i) {
      if (w[i] < 1.0f && i != index(Joint::HipRight)) continue;
      if (i == index(Joint::HipRight) && w[index(Joint::HipLeft)] < 1.0f) continue;
      if (kept[i] == kNoiseLengthSamples) continue;
      const auto [from, to] = featureEnds(i);
      lengths[i][kept[i]] = (still[k][to] - still[k][from]).norm();
      dirs[i][kept[i]++] = f[i];
    }
  }
  std::array<float, kNoiseLengthSamples> scratch;
  for (std::size_t i = 1; i < kJointCount; ++i) {
    const std::size_t n = kept[i];
    if (n < kMinNoiseSamples) continue;
    out.length[i] = median(std::span(lengths[i].data(), n));
    out.sigma[i] = std::clamp(stillSpread(std::span(dirs[i].data(), n), scratch, typical.sigma[i]),
                              0.25f * typical.sigma[i], 4.0f * typical.sigma[i]);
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
