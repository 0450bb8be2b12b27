#pragma once
// A person's progress on one routine, from the stored history (SPEC §8): the Mann-Kendall test
// with Sen's slope (core/trend.hpp) on the session costs, as the result screen's chart takes it.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "core/trend.hpp"
#include "store/session_db.hpp"

namespace tandem::store {

// The chart and the trend use the latest sessions only: the question a person asks is "am I
// getting better lately", and 30 points (a month of daily visits) stay legible on the chart.
inline constexpr std::size_t kTrendHistoryMax = 30;

struct Progress {
  std::vector<float> costHistory;  // oldest first, the latest session last
  TrendResult stats;               // Mann-Kendall over costHistory
  float slope = 0;                 // Sen's slope, cost per session
  float intercept = 0;             // median of (x_i - slope i), i = 0 at the first point
  TrendVerdict verdict = TrendVerdict::NotEnoughData;
};

// The fewest sessions with which the two-sided test at alpha can reach a verdict at all (a
// strictly monotonic series); fewer read "not enough data" rather than "no clear trend".
std::size_t fewestSessionsForVerdict(double alpha);

// From costs oldest first (only the last kTrendHistoryMax are used).
Progress progressOf(std::span<const double> costs, double alpha = 0.05);
Result<Progress> progressFor(SessionDb& db, std::int64_t profileId, std::string_view routineId,
                             double alpha = 0.05);

}  // namespace tandem::store
