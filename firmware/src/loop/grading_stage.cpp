#include "loop/grading_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "display/screens.hpp"

namespace tandem::loop {

Result<void> GradingStage::configure(std::span<const Routine> routines, std::size_t window) {
  if (routines.empty()) return fail(ErrorCode::NotFound, "no routine to grade against");
  std::size_t longest = 0, longestTake = 0;
  features_.clear();
  moreTakes_.clear();
  nu_.clear();
  for (const Routine& r : routines) {
    if (r.frames.empty()) return fail(ErrorCode::BadInput, "routine '" + r.id + "' has no frames");
    // The frames are in the expert's body frame (SPEC §9), so the frame found again here is the
    // identity; the same call as `tandem score` gives the product features, their confidences
    // and the expert's noise floor from the stillest second.
    auto f = routineFeatures(r.frames);
    if (!f) return fail(f.error().code, "routine '" + r.id + "': " + f.error().message);
    longest = std::max(longest, f->features.size());
    features_.push_back(std::move(*f));
    nu_.push_back(r.nu);
    std::vector<RoutineFeatures>& takes = moreTakes_.emplace_back();
    for (const std::vector<Skeleton>& take : r.moreTakes) {
      auto t = routineFeatures(take);
      if (!t) return fail(t.error().code, "routine '" + r.id + "': a take: " + t.error().message);
      longestTake = std::max(longestTake, t->features.size());
      takes.push_back(std::move(*t));
    }
  }
  if (auto c = grader_.configure(longest, window); !c) return c;
  // The session replayed against the further takes is as long as the grader keeps for its own
  // replay (twice the longest routine).
  session_.assign(longestTake > 0 ? 2 * longest : 0, Skeleton{});
  if (longestTake > 0) {
    if (auto c =
            takeGrader_.configure(longestTake, window, GradingMethod::Product, session_.size());
        !c) {
      return c;
    }
  }
  still_.assign(kStillFrames, Skeleton{});
  stillNext_ = stillCount_ = 0;
  select(0);
  return {};
}

void GradingStage::select(std::size_t routine) noexcept {
  selected_ = std::min(routine, features_.size() - 1);
  // Within the capacity configured for the longest routine: no allocation, cannot fail.
  const RoutineFeatures& f = features_[selected_];
  (void)grader_.setRoutine(f.features, nu_[selected_], f.weights, f.noise);
  pushed_ = 0;
  sessionFrames_ = 0;
}

void GradingStage::observeStill(const Skeleton& userInBodyFrame) noexcept {
  if (still_.empty()) return;
  still_[stillNext_] = userInBodyFrame;
  stillNext_ = (stillNext_ + 1) % still_.size();
  stillCount_ = std::min(stillCount_ + 1, still_.size());
}

void GradingStage::measureUserNoise() noexcept {
  if (stillCount_ == 0) {
    grader_.setUserNoise(typicalFeatureNoise());
    return;
  }
  // Oldest first (in place: no allocation).
  const auto begin = still_.begin();
  if (stillCount_ == still_.size())
    std::rotate(begin, begin + static_cast<std::ptrdiff_t>(stillNext_), still_.end());
  const std::span<const Skeleton> frames(still_.data(), stillCount_);
  // Per feature the least noise over the one-second windows (the person may shift or settle
  // during part of the countdown; sway and steps only add to the spread).
  constexpr std::size_t kSecond = 30;
  FeatureNoise best = measureFeatureNoise(frames.first(std::min(kSecond, frames.size())));
  for (std::size_t from = kSecond; from + kSecond <= frames.size(); from += kSecond) {
    const FeatureNoise n = measureFeatureNoise(frames.subspan(from, kSecond));
    for (std::size_t i = 1; i < kJointCount; ++i) {
      if (n.length[i] > 0 && (best.length[i] <= 0 || n.sigma[i] < best.sigma[i])) {
        best.sigma[i] = n.sigma[i];
        best.length[i] = n.length[i];
      }
    }
  }
  grader_.setUserNoise(best);
  stillNext_ = stillCount_ = 0;
}

void GradingStage::reset() noexcept {
  measureUserNoise();
  grader_.reset();
  pushed_ = 0;
  sessionFrames_ = 0;
  closed_.fill(0.0f);
  closedD_.fill(0.0f);
  closedCost_ = 0;
}

void GradingStage::finish() noexcept {
  // Against each of the routine's takes, combined by the one rule (TakeCombiner, grading.hpp):
  // the first through the session's own grader, once (a replay of the session), the further ones
  // by pushing the kept session through another grader (within the capacity of configure(): no
  // allocation).
  TakeCombiner takes;
  JointCosts ranking{};
  closedD_ = grader_.closedJointCosts(&ranking);
  takes.add(grader_.sessionCostOf(ranking), ranking);
  if (sessionFrames_ == pushed_) {
    for (const RoutineFeatures& t : moreTakes_[selected_]) {
      (void)takeGrader_.setRoutine(t.features, nu_[selected_], t.weights, t.noise);
      takeGrader_.setUserNoise(grader_.userNoise());
      for (std::size_t k = 0; k < sessionFrames_; ++k) takeGrader_.push(session_[k]);
      const JointCosts d = takeGrader_.closedJointCosts(&ranking);
      if (takes.add(takeGrader_.sessionCostOf(ranking), ranking)) closedD_ = d;
    }
  }
  closedCost_ = takes.sessionCost();
  closed_ = grader_.limbScoresOf(closedD_);
}

void GradingStage::push(const Skeleton& userInBodyFrame) noexcept {
  grader_.push(userInBodyFrame);
  if (sessionFrames_ == pushed_ && sessionFrames_ < session_.size())
    session_[sessionFrames_++] = userInBodyFrame;
  ++pushed_;
}

void GradingStage::liveScores(std::array<float, kLimbCount>& out) const noexcept {
  if (pushed_ == 0) {
    out.fill(display::kUngraded);
    return;
  }
  const LimbScores& z = grader_.liveScores();
  std::copy(z.begin(), z.end(), out.begin());
}

float GradingStage::liveCost() const noexcept {
  if (pushed_ == 0) return std::numeric_limits<float>::quiet_NaN();
  return grader_.sessionCostOf(grader_.liveCosts());
}

namespace {

// The limbs in order of score, worst first, those without a score (NaN) left out.
std::size_t worstOf(const LimbScores& z, std::span<std::size_t> out) noexcept {
  std::array<std::size_t, kLimbCount> order{};
  std::size_t graded = 0;
  for (std::size_t l = 0; l < kLimbCount; ++l)
    if (!std::isnan(z[l])) order[graded++] = l;
  // std::sort (not stable_sort, which may take a heap buffer); ties in limb order.
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(graded),
            [&](std::size_t a, std::size_t b) { return z[a] < z[b] || (z[a] == z[b] && a < b); });
  const std::size_t n = std::min(out.size(), graded);
  std::copy_n(order.begin(), n, out.begin());
  return n;
}

}  // namespace

std::size_t GradingStage::worstLiveLimbs(std::span<std::size_t> out) const noexcept {
  return worstOf(grader_.liveScores(), out);
}

std::size_t GradingStage::worstLimbs(std::span<std::size_t> out) const noexcept {
  return worstOf(closed_, out);
}

}  // namespace tandem::loop
