#pragma once
// Progress over sessions (SPEC §8; paper III-C): the Mann-Kendall trend test on a series of
// session costs, with Sen's slope for the size of the change.
//   S = sum over i < j of sgn(x_j - x_i)
//   Var(S) = [n(n-1)(2n+5) - sum over tie groups t of t(t-1)(2t+5)] / 18
//   z = (S - 1)/sqrt(Var) if S > 0, (S + 1)/sqrt(Var) if S < 0, else 0   (continuity correction)
//   p = 2 (1 - Phi(|z|))                                               (two-sided, normal approx.)
//   Sen's slope = median over i < j of (x_j - x_i) / (j - i)
// Costs fall as a person improves, so a significant negative trend reads "improving".

#include <span>
#include <string_view>

namespace tandem {

// NotEnoughData: fewer sessions than the test needs to reach a verdict at all (store/progress
// decides it; mannKendall() itself answers one of the other three).
enum class TrendVerdict { Improving, NoClearTrend, GettingWorse, NotEnoughData };

struct TrendResult {
  std::size_t n = 0;
  long s = 0;
  double varS = 0;
  double z = 0;
  double p = 1;
  double senSlope = 0;
  TrendVerdict verdict = TrendVerdict::NoClearTrend;
};

// alpha: the significance level for a verdict other than "no clear trend".
TrendResult mannKendall(std::span<const double> costs, double alpha = 0.05);

std::string_view verdictText(TrendVerdict v);

}  // namespace tandem
