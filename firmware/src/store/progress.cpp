#include "store/progress.hpp"

#include "core/base/statistics.hpp"

#include <algorithm>

namespace tandem::store {

std::size_t fewestSessionsForVerdict(double alpha) {
  for (std::size_t n = 2; n < 64; ++n) {
    std::vector<double> falling(n);
    for (std::size_t i = 0; i < n; ++i) falling[i] = static_cast<double>(n - i);
    if (mannKendall(falling, alpha).verdict != TrendVerdict::NoClearTrend) return n;
  }
  return 64;
}

Progress progressOf(std::span<const double> costs, double alpha) {
  if (costs.size() > kTrendHistoryMax) costs = costs.last(kTrendHistoryMax);
  Progress p;
  p.costHistory.reserve(costs.size());
  for (double c : costs) p.costHistory.push_back(static_cast<float>(c));
  p.stats = mannKendall(costs, alpha);
  if (costs.size() < 2) return p;
  p.slope = static_cast<float>(p.stats.senSlope);
  // Sen's intercept: the median of x_i - slope * i, so that the line passes through the middle.
  std::vector<double> residual(costs.size());
  for (std::size_t i = 0; i < costs.size(); ++i) {
    residual[i] = costs[i] - p.stats.senSlope * static_cast<double>(i);
  }
  p.intercept = static_cast<float>(median(residual));
  if (costs.size() >= fewestSessionsForVerdict(alpha)) p.verdict = p.stats.verdict;
  return p;
}

Result<Progress> progressFor(SessionDb& db, std::int64_t profileId, std::string_view routineId,
                             double alpha) {
  auto s = db.sessions(profileId, routineId);
  if (!s) return std::unexpected(s.error());
  std::vector<double> costs;
  costs.reserve(s->size());
  for (const StoredSession& x : *s) costs.push_back(static_cast<double>(x.record.sessionCost));
  return progressOf(costs, alpha);
}

}  // namespace tandem::store
