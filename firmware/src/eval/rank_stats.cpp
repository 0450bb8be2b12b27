#include "eval/rank_stats.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace tandem::eval {
namespace {

// Ranks 1..n, each run of equal values given the mean of the ranks it spans.
std::vector<double> averageRanks(std::span<const float> v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::ranges::sort(order, [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double mean = 0.5 * double(i + j) + 1.0;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = mean;
    i = j + 1;
  }
  return rank;
}

}  // namespace

float areaUnderCurve(std::span<const float> correct, std::span<const float> mistaken) {
  if (correct.empty() || mistaken.empty()) return std::nanf("");
  double wins = 0;
  for (float m : mistaken) {
    for (float c : correct) wins += m > c ? 1.0 : m == c ? 0.5 : 0.0;
  }
  return static_cast<float>(wins / double(correct.size() * mistaken.size()));
}

float spearman(std::span<const float> x, std::span<const float> y) {
  if (x.size() != y.size() || x.size() < 2) return std::nanf("");
  const std::vector<double> rx = averageRanks(x), ry = averageRanks(y);
  const double mean = 0.5 * double(x.size() + 1);  // of ranks 1..n, ties included
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (rx[k] - mean) * (ry[k] - mean);
    sxx += (rx[k] - mean) * (rx[k] - mean);
    syy += (ry[k] - mean) * (ry[k] - mean);
  }
  if (sxx <= 0 || syy <= 0) return std::nanf("");
  return static_cast<float>(sxy / std::sqrt(sxx * syy));
}

}  // namespace tandem::eval
