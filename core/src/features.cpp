#include "core/features.hpp"

#include <algorithm>
#include <cmath>

namespace tandem {

float stateWeight(TrackingState s) noexcept {
  switch (s) {
    case TrackingState::Tracked:
      return 1.0f;
    case TrackingState::Inferred:
      return kInferredWeight;
    case TrackingState::NotTracked:
      break;
  }
  return 0.0f;
}

void jointDirections(const Skeleton& s, JointDirections& out,
                     const JointDirections* fallback) noexcept {
  out[kRootJoint] = Vec3::Zero();
  for (std::size_t i = 1; i < kJointCount; ++i) {
    const Vec3 d = s[i] - s[static_cast<std::size_t>(parentOf(i))];
    const float len = d.norm();
    if (len >= kMinLimbLengthM) {
      out[i] = d / len;
    } else {
      out[i] = fallback ? (*fallback)[i] : Vec3::Zero();
    }
  }
}

void productFeatures(const Skeleton& s, JointDirections& out, JointWeights& weights,
                     const JointDirections* fallback,
                     const std::array<float, kJointCount>* lengths) noexcept {
  constexpr std::size_t hipR = index(Joint::HipRight);
  out[kRootJoint] = Vec3::Zero();
  weights[kRootJoint] = 0.0f;
  for (std::size_t i = 1; i < kJointCount; ++i) {
    const auto [from, to] = featureEnds(i);
    const Vec3 d = s[to] - s[from];
    const float len = d.norm();
    float w = std::min(stateWeight(s.state[from]), stateWeight(s.state[to]));
    if (len < kMinLimbLengthM) w = 0.0f;
    if (lengths && (*lengths)[i] > 0.0f) {
      const float e = std::fabs(len / (*lengths)[i] - 1.0f);
      w *= std::clamp((kLengthRejection - e) / (kLengthRejection - kLengthTolerance), 0.0f, 1.0f);
    }
    if (w > 0.0f || !fallback) {
      out[i] = len >= kMinLimbLengthM ? Vec3(d / len) : Vec3::Zero();
    } else {
      out[i] = (*fallback)[i];
    }
    weights[i] = i == hipR ? 0.0f : w;
  }
}

}  // namespace tandem
