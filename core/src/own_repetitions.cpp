#include "core/own_repetitions.hpp"

#include "core/base/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem {
namespace {

float squaredDifference(const JointDirections& a, const JointDirections& b) noexcept {
  float d = 0;
  for (std::size_t i = 0; i < kJointCount; ++i) d += (a[i] - b[i]).squaredNorm();
  return d;
}

}  // namespace

void OwnMotion::configure(std::size_t maxFrames) {
  poses_.clear();
  poses_.reserve(maxFrames);
  scratch_.assign(std::max(kOwnMaxPeriodFrames + 1, maxFrames), 0.0f);
  reach_.assign(maxFrames / kOwnMinPeriodFrames + 1, 0.0f);
  sorted_.assign(reach_.size(), 0.0f);
  starts_.assign(reach_.size(), 0);
  reset();
}

void OwnMotion::reset() noexcept {
  poses_.clear();
  overflow_ = false;
  wholes_ = 0;
}

void OwnMotion::push(const JointDirections& pose) noexcept {
  if (poses_.size() < poses_.capacity())
    poses_.push_back(pose);
  else
    overflow_ = true;
}

float OwnMotion::variance() const noexcept {
  JointDirections mean = zeroJoints();
  for (const JointDirections& p : poses_)
    for (std::size_t i = 0; i < kJointCount; ++i) mean[i] += p[i];
  for (Vec3& v : mean) v /= float(poses_.size());
  float sum = 0;
  for (const JointDirections& p : poses_) sum += squaredDifference(p, mean);
  return sum / float(poses_.size());
}

float OwnMotion::lagDistance(std::size_t lag) const noexcept {
  const std::size_t n = poses_.size() - lag;
  float sum = 0;
  for (std::size_t t = 0; t < n; ++t) sum += squaredDifference(poses_[t + lag], poses_[t]);
  return sum / float(n);
}

float OwnMotion::stillNoise() noexcept {
  // The distance between poses kOwnStillLagFrames apart where the person moves least: the
  // kOwnStillShare quantile over the recording, so that the person's still frames decide it
  // however long they move.
  if (poses_.size() <= kOwnStillLagFrames) return 0;
  const std::size_t n = poses_.size() - kOwnStillLagFrames;
  for (std::size_t t = 0; t < n; ++t)
    scratch_[t] = squaredDifference(poses_[t + kOwnStillLagFrames], poses_[t]);
  const auto at = scratch_.begin() + static_cast<std::ptrdiff_t>(kOwnStillShare * float(n - 1));
  std::nth_element(scratch_.begin(), at, scratch_.begin() + static_cast<std::ptrdiff_t>(n));
  return std::sqrt(*at);
}

float OwnMotion::typicalRange(std::size_t period, std::size_t onset, std::size_t offset) noexcept {
  // The median, over the moving span's windows of a period, of the furthest a window goes from
  // its first pose.
  std::size_t windows = 0;
  for (std::size_t t = onset; t + period <= offset && windows < sorted_.size(); t += period) {
    float most = 0;
    for (std::size_t s = t + 1; s < t + period; ++s)
      most = std::max(most, squaredDifference(poses_[s], poses_[t]));
    sorted_[windows++] = std::sqrt(most);
  }
  return windows == 0 ? 0.0f : median(std::span(sorted_).first(windows));
}

float OwnMotion::matchDistance(std::size_t from, std::size_t at, std::size_t period) const noexcept {
  const std::size_t n = std::min(period, poses_.size() - at);
  float sum = 0;
  for (std::size_t t = 0; t < n; ++t) sum += squaredDifference(poses_[from + t], poses_[at + t]);
  return sum / float(n);
}

OwnRepeats OwnMotion::repeats(bool underWay, std::size_t shortestPeriod) noexcept {
  shortestPeriod = std::max(shortestPeriod, kOwnMinPeriodFrames);
  const std::size_t n = poses_.size();
  OwnRepeats out;
  wholes_ = 0;
  if (overflow_ || n < 2 * kOwnMinPeriodFrames) return out;
  float furthest = 0;
  for (const JointDirections& p : poses_)
    furthest = std::max(furthest, squaredDifference(p, poses_.front()));
  out.furthest = std::sqrt(furthest);
  const float twiceVariance = 2 * variance();
  if (twiceVariance <= 0) return out;
  const float noise = stillNoise();  // before scratch_ holds the lags' differences
  const std::size_t longest =
      std::min(kOwnMaxPeriodFrames, static_cast<std::size_t>(kOwnMaxPeriodShare * float(n)));
  if (longest <= shortestPeriod + 1) return out;
  for (std::size_t lag = shortestPeriod; lag <= longest; ++lag)
    scratch_[lag] = lagDistance(lag) / twiceVariance;
  // Where the person starts to move: further from their first pose than kOwnMoveShare of their
  // furthest.
  const float moving = kOwnMoveShare * kOwnMoveShare * furthest;
  std::size_t onset = 0;
  while (onset < n && squaredDifference(poses_[onset], poses_.front()) < moving) ++onset;
  float furthestEnd = 0;
  for (const JointDirections& p : poses_)
    furthestEnd = std::max(furthestEnd, squaredDifference(p, poses_.back()));
  std::size_t offset = n;
  while (offset > onset && squaredDifference(poses_[offset - 1], poses_.back()) < kOwnMoveShare * kOwnMoveShare * furthestEnd) --offset;
  // A period is one of motion, not of the tracker's jitter through a held pose: within it the
  // person goes kOwnNoiseRange times further than they jitter when still.
  const float leastRange = kOwnNoiseRange * noise;
  std::size_t period = 0;
  for (std::size_t lag = shortestPeriod + 1; lag < longest && period == 0; ++lag)
    if (scratch_[lag] < kOwnPeriodDistance && scratch_[lag] <= scratch_[lag - 1] &&
        scratch_[lag] <= scratch_[lag + 1] && typicalRange(lag, onset, offset) > leastRange)
      period = lag;
  if (period == 0) return out;
  const std::size_t from = onset - std::min(onset, period / 4);
  const std::size_t window = static_cast<std::size_t>(kOwnWindowShare * float(period));
  if (from + window > n) return out;
  const std::size_t last = n - window;  // the last lag whose window holds enough of a period
  // The match at each lag from the template's start, in scratch_ (reused: the period is found).
  const std::size_t lags = last - from + 1;
  for (std::size_t k = 0; k < lags; ++k)
    scratch_[k] = matchDistance(from, from + k, period) / twiceVariance;
  out.period = period;
  // A repetition ends where the person comes back: a recording that ends further from the
  // template's first pose than kOwnReturnShare of the furthest ends in a half-done repetition,
  // and a last match whose window the recording cuts short is then not one.
  const bool endsAtRest =
      squaredDifference(poses_.back(), poses_[from]) < kOwnReturnShare * kOwnReturnShare * furthest;
  out.spanned = static_cast<std::size_t>(float(offset - onset) / float(period) +
                                         (underWay ? 0.0f : kOwnRestShare));
  const std::size_t half = period / 2;
  std::size_t lastCounted = std::numeric_limits<std::size_t>::max(), matches = 0;
  for (std::size_t k = 0; k < lags && matches < reach_.size(); ++k) {
    if (scratch_[k] >= kOwnMatchDistance) continue;
    const std::size_t lo = k - std::min(k, half), hi = std::min(lags - 1, k + half);
    bool smallest = true;
    for (std::size_t j = lo; j <= hi && smallest; ++j) smallest = scratch_[j] >= scratch_[k] || j == k;
    if (!smallest) continue;
    if (lastCounted != std::numeric_limits<std::size_t>::max() && k - lastCounted <= half) continue;
    lastCounted = k;
    if ((underWay || !endsAtRest) && from + k + period > n) continue;
    // How far the matched period goes from the template's first pose.
    float most = 0;
    const std::size_t end = std::min(n, from + k + period);
    for (std::size_t t = from + k; t < end; ++t)
      most = std::max(most, squaredDifference(poses_[t], poses_[from]));
    starts_[matches] = from + k;
    reach_[matches++] = std::sqrt(most);
  }
  // A match short of kOwnHalfShare of the median match's reach is a half repetition: the same
  // motion, not as far.
  std::copy_n(reach_.begin(), matches, sorted_.begin());
  const float typical = median(std::span(sorted_).first(matches));
  std::size_t halves = 0;
  for (std::size_t k = 0; k < matches; ++k) {
    if (reach_[k] < kOwnHalfShare * typical)
      ++halves;
    else
      starts_[out.count++] = starts_[k];  // k >= out.count: the whole ones move to the front
  }
  wholes_ = out.count;
  out.spanned -= std::min(out.spanned, halves);
  return out;
}

}  // namespace tandem
