#pragma once
// The grading evaluation (SPEC §13 "Grading", paper III-B): performances graded against an
// expert's by both methods, with the figures a coach needs to trust the grade: session costs,
// their separation (AUC), the limb named worst, and the final and live limb scores.

#include <array>
#include <string>
#include <vector>

#include "core/grading.hpp"
#include "eval/rank_stats.hpp"

namespace tandem::eval {

// Thresholds of SPEC §7.1's test, as the colour map reads them: 0.6 is where green turns
// yellow (the third of five stops lies at 0.5, yellow at 0.25; 0.6 leaves a margin above the
// middle stop), 0.3 is well into yellow-to-red.
inline constexpr float kGoodLimb = 0.6f;
inline constexpr float kWrongLimb = 0.3f;
inline constexpr float kLiveShare = 0.95f;

struct Performance {
  std::string who;  // e.g. "person 2 (1.55 m, tempo 0.93, lean -3.0)"
  bool mistaken = false;
  float cost = 0;
  LimbScores finalScores{};
  std::size_t worstLimb = 0;
  float liveGoodShare = 1;  // the lowest over limbs: share of graded frames with live Z >= 0.6
  std::size_t liveWorstLimb = 0;
};

struct MethodResult {
  std::vector<Performance> performances;
  float auc = 0;                // P(mistaken costs more than correct), ties half
  bool separated = false;       // every mistaken costs more than every correct
  bool correctAllGood = false;  // every correct: every limb >= 0.6 at the end and live
  bool mistakesNamed = false;   // every mistaken: worst limb among the moved ones, Z < 0.3
};

struct GroupResult {
  std::string name;                     // exercise or gesture
  std::vector<std::size_t> movedLimbs;  // limbs the mistake moves (empty: unknown)
  MethodResult paper, product;
};

// Grades every performance against the expert by one method and fills the figures.
Result<MethodResult> evaluate(const std::vector<Skeleton>& expert,
                              const std::vector<std::pair<std::string, bool>>& labels,
                              const std::vector<std::vector<Skeleton>>& performances,
                              const std::vector<std::size_t>& movedLimbs, GradingOptions options);

}  // namespace tandem::eval
