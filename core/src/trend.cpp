#include "core/trend.hpp"

#include "core/base/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace tandem {

TrendResult mannKendall(std::span<const double> x, double alpha) {
  TrendResult r;
  const std::size_t n = x.size();
  r.n = n;
  if (n < 2) return r;

  std::vector<double> slopes;
  slopes.reserve(n * (n - 1) / 2);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = x[j] - x[i];
      r.s += (d > 0) - (d < 0);
      slopes.push_back(d / static_cast<double>(j - i));
    }
  }

  // Tie groups: runs of equal values in the sorted series.
  std::vector<double> sorted(x.begin(), x.end());
  std::ranges::sort(sorted);
  double tieTerm = 0;
  for (std::size_t i = 0; i < n;) {
    std::size_t k = i;
    while (k < n && sorted[k] == sorted[i]) ++k;
    const double t = static_cast<double>(k - i);
    tieTerm += t * (t - 1) * (2 * t + 5);
    i = k;
  }
  const double nn = static_cast<double>(n);
  r.varS = (nn * (nn - 1) * (2 * nn + 5) - tieTerm) / 18.0;

  if (r.varS > 0) {
    const double sd = std::sqrt(r.varS);
    if (r.s > 0) r.z = (static_cast<double>(r.s) - 1) / sd;
    if (r.s < 0) r.z = (static_cast<double>(r.s) + 1) / sd;
  }
  r.p = std::erfc(std::abs(r.z) / std::sqrt(2.0));  // = 2 (1 - Phi(|z|))

  r.senSlope = median(slopes);

  if (r.p < alpha && r.s < 0) r.verdict = TrendVerdict::Improving;
  if (r.p < alpha && r.s > 0) r.verdict = TrendVerdict::GettingWorse;
  return r;
}

std::string_view verdictText(TrendVerdict v) {
  switch (v) {
    case TrendVerdict::Improving: return "improving";
    case TrendVerdict::NoClearTrend: return "no clear trend";
    case TrendVerdict::GettingWorse: return "getting worse";
    case TrendVerdict::NotEnoughData: return "not enough data";
  }
  return "?";
}

}  // namespace tandem
