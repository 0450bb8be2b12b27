#include "core/coaching/session_score.hpp"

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
