#include "loop/grading_stage.hpp"

#include <algorithm>
#include <numeric>

#include "display/screens.hpp"

namespace tandem::loop {

Result<void> GradingStage::configure(std::span<const Routine> routines, std::size_t window) {
  if (routines.empty()) return fail(ErrorCode::NotFound, "no routine to grade against");
  std::size_t longest = 0;
  features_.clear();
  nu_.clear();
  for (const Routine& r : routines) {
    if (r.frames.empty()) return fail(ErrorCode::BadInput, "routine '" + r.id + "' has no frames");
    // The frames are already in the expert's body frame (SPEC §9): features straight away.
    std::vector<JointDirections> f(r.frames.size());
    for (std::size_t k = 0; k < r.frames.size(); ++k)
      jointDirections(r.frames[k], f[k], k > 0 ? &f[k - 1] : nullptr);
    longest = std::max(longest, f.size());
    features_.push_back(std::move(f));
    nu_.push_back(r.nu);
  }
  if (auto c = grader_.configure(longest, window); !c) return c;
  select(0);
  return {};
}

void GradingStage::select(std::size_t routine) noexcept {
  selected_ = std::min(routine, features_.size() - 1);
  // Within the capacity configured for the longest routine: no allocation, cannot fail.
  (void)grader_.setRoutine(features_[selected_], nu_[selected_]);
  pushed_ = 0;
}

void GradingStage::reset() noexcept {
  grader_.reset();
  pushed_ = 0;
}

void GradingStage::push(const Skeleton& userInBodyFrame) noexcept {
  grader_.push(userInBodyFrame);
  ++pushed_;
}

void GradingStage::liveScores(std::array<float, kLimbCount>& out) const noexcept {
  if (pushed_ == 0) {
    out.fill(display::kUngraded);
    return;
  }
  const LimbScores& z = grader_.limbScores();
  std::copy(z.begin(), z.end(), out.begin());
}

std::size_t GradingStage::worstLimbs(std::span<std::size_t> out) const noexcept {
  std::array<std::size_t, kLimbCount> order{};
  std::iota(order.begin(), order.end(), std::size_t{0});
  const LimbScores& z = grader_.limbScores();
  // std::sort (not stable_sort, which may take a heap buffer); ties in limb order.
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return z[a] < z[b] || (z[a] == z[b] && a < b); });
  const std::size_t n = std::min(out.size(), order.size());
  std::copy_n(order.begin(), n, out.begin());
  return n;
}

}  // namespace tandem::loop
