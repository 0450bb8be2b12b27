#include "core/coaching/session_score.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/grading.hpp"

namespace tandem::coaching {

Result<float> stillCost(std::span<const Skeleton> routineFrames, const Sensitivity& nu) {
  if (routineFrames.empty()) return fail(ErrorCode::BadInput, "a routine without frames");
  std::vector<Skeleton> still(routineFrames.size(), routineFrames.front());
  for (std::size_t k = 0; k < still.size(); ++k)
    still[k].timestampUs = routineFrames[k].timestampUs;
  GradingOptions options;
  options.nu = nu;
  auto graded = gradeRecording(routineFrames, still, options);
  if (!graded) return fail(graded.error().code, "still cost: " + graded.error().message);
  return graded->sessionCost;
}

namespace {

// Each take against the others: the largest session cost, and per joint the mean of its terms.
struct TakesAgainstEachOther {
  float spread = 0;
  JointCosts floor{};
};

Result<TakesAgainstEachOther> gradeTakesAgainstEachOther(
    std::span<const std::vector<Skeleton>> takes, const Sensitivity& nu) {
  if (takes.size() < 2) return fail(ErrorCode::BadInput, "a spread needs two takes or more");
  GradingOptions options;
  options.nu = nu;
  options.window = kSpreadWindow;
  TakesAgainstEachOther out;
  std::vector<std::vector<Skeleton>> others;
  for (std::size_t k = 0; k < takes.size(); ++k) {
    others.clear();
    for (std::size_t j = 0; j < takes.size(); ++j)
      if (j != k) others.push_back(takes[j]);
    auto graded = gradeAgainstTakes(others, takes[k], options);
    if (!graded) return fail(graded.error().code, "take spread: " + graded.error().message);
    out.spread = std::max(out.spread, graded->sessionCost);
    for (std::size_t j = 0; j < kJointCount; ++j)
      out.floor[j] += graded->rankingCosts[j] / static_cast<float>(takes.size());
  }
  return out;
}

}  // namespace

Result<float> takeSpread(std::span<const std::vector<Skeleton>> takes, const Sensitivity& nu) {
  auto graded = gradeTakesAgainstEachOther(takes, nu);
  if (!graded) return std::unexpected(graded.error());
  return graded->spread;
}

Result<JointCosts> takeFloor(std::span<const std::vector<Skeleton>> takes, const Sensitivity& nu) {
  if (takes.size() < 2) return JointCosts{};
  auto graded = gradeTakesAgainstEachOther(takes, nu);
  if (!graded) return std::unexpected(graded.error());
  return graded->floor;
}

Result<JointCosts> scoreFloor(const Routine& routine, SessionSource source) {
  if (source == SessionSource::Skeletons) return JointCosts{};
  if (routine.trackerFloor) return *routine.trackerFloor;
  std::vector<std::vector<Skeleton>> takes;
  for (std::size_t k = 0; k < routine.takes(); ++k) takes.push_back(routine.take(k));
  return takeFloor(takes, routine.nu);
}

float costAboveFloor(const JointCosts& rankingCosts, const JointCosts& floor) noexcept {
  constexpr std::size_t kHipRight = index(Joint::HipRight);  // the pelvis is counted at the left
  float sum = 0.0f;
  for (std::size_t j = 1; j < kJointCount; ++j) {
    if (j == kHipRight) continue;
    if (!std::isfinite(rankingCosts[j])) return rankingCosts[j];  // scores 0, as its cost would
    const float r = rankingCosts[j], f = floor[j];
    if (r > f) sum += std::sqrt(r * r - f * f);
  }
  return sum;
}

Result<float> scoreYardstick(std::span<const std::vector<Skeleton>> takes,
                             const Sensitivity& nu) {
  if (takes.empty()) return fail(ErrorCode::BadInput, "a routine without takes");
  auto still = stillCost(takes.front(), nu);
  if (!still || takes.size() < 2) return still;
  auto spread = takeSpread(takes, nu);
  if (!spread) return spread;
  return yardstickOf(*still, *spread);
}

Result<float> scoreYardstick(const Routine& routine) {
  std::vector<std::vector<Skeleton>> takes;
  for (std::size_t k = 0; k < routine.takes(); ++k) takes.push_back(routine.take(k));
  return scoreYardstick(takes, routine.nu);
}

float yardstickOf(float stillCost, float takeSpread) noexcept {
  const float fromTakes = takeSpread / (kSpreadShare * kHalfScoreShare);
  return std::sqrt(stillCost * std::max(stillCost, fromTakes));
}

int sessionScore(float sessionCost, float stillCostOfRoutine) noexcept {
  if (!std::isfinite(sessionCost) || !std::isfinite(stillCostOfRoutine) || stillCostOfRoutine <= 0)
    return 0;
  const float x = std::max(0.0f, sessionCost) / (kHalfScoreShare * stillCostOfRoutine);
  const float score = 100.0f * std::exp2(-(x * x) * (x * x));
  return static_cast<int>(std::lround(score));
}

std::string_view scoreWord(int score) noexcept {
  if (score >= kExcellentFrom) return "Excellent";
  if (score >= kGoodFrom) return "Good";
  return "Keep practising";
}

}  // namespace tandem::coaching
