#include "core/limb_scores.hpp"

#include <cmath>

namespace tandem {

Sensitivity paperSensitivity() noexcept {
  Sensitivity nu{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const bool hipsAndBelow = j == index(Joint::HipCenter) || j >= index(Joint::HipLeft);
    nu[j] = hipsAndBelow ? 30.0f : 10.0f;
  }
  return nu;
}

Sensitivity defaultSensitivity() noexcept {
  Sensitivity nu = paperSensitivity();
  nu[index(Joint::Spine)] = nu[index(Joint::ShoulderCenter)] = 30.0f;
  return nu;
}

void limbScores(const JointCosts& d, const Sensitivity& nu, LimbScores& out) noexcept {
  for (std::size_t limb = 0; limb < kLimbCount; ++limb) {
    const std::size_t i = limbChild(limb);
    const std::size_t j = limbParent(limb);
    const float dj = j == kRootJoint ? 0.0f : d[j];
    out[limb] = std::exp(-(nu[i] * d[i] + nu[j] * dj) / 2.0f);
  }
}

float sessionCost(const JointCosts& d) noexcept {
  float sum = 0.0f;
  for (std::size_t i = 1; i < kJointCount; ++i) sum += d[i];
  return sum;
}

std::size_t worstLimb(const LimbScores& z) noexcept {
  std::size_t worst = 0;
  for (std::size_t k = 1; k < kLimbCount; ++k) {
    if (z[k] < z[worst]) worst = k;
  }
  return worst;
}

}  // namespace tandem
