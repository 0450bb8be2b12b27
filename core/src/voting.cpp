#include "core/voting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace tandem {

void selfOcclusionDistances(const Skeleton& s, std::array<float, kJointCount>& d) noexcept {
  for (std::size_t i = 0; i < kJointCount; ++i) {
    float best = std::numeric_limits<float>::infinity();
    for (std::size_t k = 0; k < kJointCount; ++k) {
      if (k == i || connected(i, k) || s.state[k] == TrackingState::NotTracked) continue;
      best = std::min(best, (s[i] - s[k]).squaredNorm());
    }
    d[i] = std::isfinite(best) ? best : 0.0f;
  }
}

Vec3 closestOnSphere(const Vec3& m, const Vec3& centre, float radius,
                     const Vec3& fallbackDir) noexcept {
  const Vec3 v = m - centre;
  const float len = v.norm();
  if (len > 1e-9f) return centre + v * (radius / len);
  const float f = fallbackDir.norm();
  return centre + (f > 1e-9f ? Vec3(fallbackDir / f) : Vec3::UnitY()) * radius;
}

SphereSolution sqpOnSphere(std::span<const Vec3> reported, std::span<const float> weights,
                           const Vec3& centre, float radius, const Vec3& start, float tolerance,
                           int maxIterations) noexcept {
  // f(x) = sum_s w_s ||x - p_s||^2, g(x) = ||x - c||^2 - r^2, L = f + lambda g.
  // grad_x L = 2 W x - 2 sum w_s p_s + 2 lambda (x - c), Hessian 2 (W + lambda) I, grad g = 2(x-c).
  // Newton on the KKT conditions:
  //   [2(W + lambda) I   2(x - c)] [dx     ]   [-grad_x L]
  //   [2(x - c)^T        0       ] [dlambda] = [-g       ]
  double wsum = 0;
  Eigen::Vector3d wp = Eigen::Vector3d::Zero();
  for (std::size_t s = 0; s < reported.size(); ++s) {
    wsum += weights[s];
    wp += double(weights[s]) * reported[s].cast<double>();
  }
  const Eigen::Vector3d c = centre.cast<double>();
  Eigen::Vector3d x = start.cast<double>();
  if ((x - c).norm() < 1e-9) x = c + Eigen::Vector3d::UnitY() * radius;  // grad g must not vanish
  // The multiplier that best satisfies stationarity at the start (least squares).
  const Eigen::Vector3d r0 = x - c;
  double lambda = -(wsum * x - wp).dot(r0) / r0.squaredNorm();

  SphereSolution out;
  for (int it = 1; it <= maxIterations; ++it) {
    const Eigen::Vector3d r = x - c;
    Eigen::Matrix4d k = Eigen::Matrix4d::Zero();
    k.topLeftCorner<3, 3>() = 2 * (wsum + lambda) * Eigen::Matrix3d::Identity();
    k.block<3, 1>(0, 3) = 2 * r;
    k.block<1, 3>(3, 0) = 2 * r.transpose();
    Eigen::Vector4d rhs;
    rhs.head<3>() = -(2 * (wsum * x - wp) + 2 * lambda * r);
    rhs(3) = -(r.squaredNorm() - double(radius) * radius);
    const Eigen::Vector4d step = k.fullPivLu().solve(rhs);
    if (!step.allFinite()) break;
    x += step.head<3>();
    lambda += step(3);
    out.iterations = it;
    if (step.head<3>().norm() < tolerance) break;
  }
  out.position = x.cast<float>();
  out.lambda = lambda;
  return out;
}

bool isSphereMinimum(const SphereSolution& s, std::span<const Vec3> reported,
                     std::span<const float> weights, const Vec3& centre, float radius) noexcept {
  if (!s.position.allFinite() || !std::isfinite(s.lambda)) return false;
  const Eigen::Vector3d x = s.position.cast<double>(), c = centre.cast<double>();
  const Eigen::Vector3d r = x - c;
  if (std::fabs(r.norm() - radius) > std::max(1e-3, 0.01 * radius)) return false;
  double wsum = 0;
  Eigen::Vector3d wp = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < reported.size(); ++k) {
    wsum += weights[k];
    wp += double(weights[k]) * reported[k].cast<double>();
  }
  // Stationary: grad f + 2 lambda r = 0, i.e. the gradient of f along r only (its tangential
  // part small against its size).
  const Eigen::Vector3d grad = 2 * (wsum * x - wp);
  const Eigen::Vector3d tangential = grad - grad.dot(r) / r.squaredNorm() * r;
  if (tangential.norm() > 1e-3 * std::max(1.0, grad.norm())) return false;
  return wsum + s.lambda > 0;  // second order: 2 (W + lambda) > 0 on the tangent plane
}

void VotingSolver::configure(std::size_t sensorCount, const LimbLengths& limbLengths,
                             const VotingOptions& options) {
  sensorCount_ = std::clamp<std::size_t>(sensorCount, 1, kMaxSensors);
  lengths_ = limbLengths;
  options_ = options;
  hasPrevious_ = false;
  sqpFallbacks_ = 0;
  voted_ = Skeleton{};
}

int guessFoundation(const Skeleton& s, std::size_t joint) noexcept {
  int seen = 0;
  for (std::size_t k = 0; k < kJointCount; ++k)
    if (k != joint && connected(joint, k) && s.state[k] == TrackingState::Tracked) ++seen;
  return seen;
}

void VotingSolver::computeWeights(std::span<const Skeleton> perSensor) noexcept {
  const std::size_t S = sensorCount_;
  std::array<std::array<float, kJointCount>, kMaxSensors> d{};
  for (std::size_t s = 0; s < S; ++s) selfOcclusionDistances(perSensor[s], d[s]);
  constexpr float kClear = kOcclusionClearM * kOcclusionClearM;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    // The clamps of eq. 1 (voting.hpp).
    float trackedMin = kClear;
    for (std::size_t s = 0; s < S; ++s) {
      d[s][i] = std::min(d[s][i], kClear);
      if (perSensor[s].state[i] == TrackingState::Tracked)
        trackedMin = std::min(trackedMin, d[s][i]);
    }
    bool anyTracked = false;
    for (std::size_t s = 0; s < S; ++s) {
      anyTracked = anyTracked || perSensor[s].state[i] == TrackingState::Tracked;
      if (perSensor[s].state[i] == TrackingState::Inferred) d[s][i] = std::min(d[s][i], trackedMin);
    }
    // No sensor sees the joint: only the best-founded guesses vote (voting.hpp).
    std::array<int, kMaxSensors> foundation{};
    int bestFoundation = 0;
    for (std::size_t s = 0; s < S && !anyTracked; ++s) {
      if (perSensor[s].state[i] != TrackingState::Inferred) continue;
      foundation[s] = guessFoundation(perSensor[s], i);
      bestFoundation = std::max(bestFoundation, foundation[s]);
    }
    float dsum = 0;
    for (std::size_t s = 0; s < S; ++s) dsum += d[s][i];
    float qsum = 0;
    for (std::size_t s = 0; s < S; ++s) {
      const float wbar = dsum > 0 ? d[s][i] / dsum : 1.0f / float(S);
      const TrackingState st = perSensor[s].state[i];
      const bool founded = anyTracked || foundation[s] == bestFoundation;
      const float h = st == TrackingState::Tracked               ? options_.theta
                      : st == TrackingState::Inferred && founded ? 1.0f - options_.theta
                                                                 : 0.0f;
      const float q = wbar * h;
      w_[s][i] = q * q * q * q;
      qsum += w_[s][i];
    }
    for (std::size_t s = 0; s < S; ++s) w_[s][i] = qsum > 0 ? w_[s][i] / qsum : 0.0f;
  }
}

const Skeleton& VotingSolver::vote(std::span<const Skeleton> perSensor) noexcept {
  const std::size_t S = std::min(sensorCount_, perSensor.size());
  if (S == 0) return voted_;
  computeWeights(perSensor);
  const Skeleton previous = voted_;
  voted_.timestampUs = perSensor[0].timestampUs;

  std::array<Vec3, kMaxSensors> reported;
  std::array<float, kMaxSensors> weights;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    iterations_[i] = 0;
    float wsum = 0, wbest = -1;
    std::size_t best = 0;
    Vec3 mean = Vec3::Zero();
    for (std::size_t s = 0; s < S; ++s) {
      reported[s] = perSensor[s][i];
      weights[s] = w_[s][i];
      wsum += weights[s];
      mean += weights[s] * reported[s];
      if (weights[s] > wbest) {
        wbest = weights[s];
        best = s;
      }
    }
    if (wsum <= 0) {
      // Nobody reports the joint: keep its last voted direction from the parent (or the first
      // sensor's guess before any vote).
      voted_.state[i] = TrackingState::Inferred;
      const int p = parentOf(i);
      if (!hasPrevious_) {
        voted_.position[i] = perSensor[0][i];
      } else if (p == kNoParent || !(lengths_[i] > 0)) {
        voted_.position[i] = previous[i];
      } else {
        const auto pj = static_cast<std::size_t>(p);
        const Vec3 dir = previous[i] - previous[pj];
        voted_.position[i] = dir.norm() > 1e-6f
                                 ? Vec3(voted_.position[pj] + dir.normalized() * lengths_[i])
                                 : previous[i];
      }
      continue;
    }
    mean /= wsum;
    voted_.state[i] = perSensor[best].state[i] == TrackingState::Tracked ? TrackingState::Tracked
                                                                         : TrackingState::Inferred;
    const int parent = parentOf(i);
    const float length = parent == kNoParent ? 0.0f : lengths_[i];
    if (parent == kNoParent || !(length > 0)) {
      voted_.position[i] = mean;  // the root, or no calibrated length: the weighted mean
      continue;
    }
    const Vec3& centre = voted_.position[static_cast<std::size_t>(parent)];
    if (options_.solve == VotingSolve::ClosedForm) {
      voted_.position[i] = closestOnSphere(mean, centre, length, reported[best] - centre);
    } else {
      const Vec3 start = options_.sqpStart == SqpStart::PreviousVote && hasPrevious_
                             ? previous[i]
                             : reported[best];
      const SphereSolution sol =
          sqpOnSphere(std::span(reported.data(), S), std::span(weights.data(), S), centre, length,
                      start, options_.sqpToleranceM, options_.sqpMaxIterations);
      iterations_[i] = sol.iterations;
      const auto rep = std::span<const Vec3>(reported.data(), S);
      const auto wts = std::span<const float>(weights.data(), S);
      if (options_.sqpFallback && !isSphereMinimum(sol, rep, wts, centre, length)) {
        voted_.position[i] = closestOnSphere(mean, centre, length, reported[best] - centre);
        ++sqpFallbacks_;
      } else {
        voted_.position[i] = sol.position;
      }
    }
  }
  hasPrevious_ = true;
  return voted_;
}

}  // namespace tandem
