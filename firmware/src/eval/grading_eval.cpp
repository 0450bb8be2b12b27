#include "eval/grading_eval.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::eval {

Result<MethodResult> evaluate(const std::vector<Skeleton>& expert,
                              const std::vector<std::pair<std::string, bool>>& labels,
                              const std::vector<std::vector<Skeleton>>& performances,
                              const std::vector<std::size_t>& movedLimbs, GradingOptions options) {
  options.traceLive = true;
  MethodResult out;
  std::vector<float> correct, mistaken;
  out.correctAllGood = out.mistakesNamed = true;
  for (std::size_t k = 0; k < performances.size(); ++k) {
    auto r = gradeRecording(expert, performances[k], options);
    if (!r) return fail(r.error().code, labels[k].first + ": " + r.error().message);
    Performance p;
    p.who = labels[k].first;
    p.mistaken = labels[k].second;
    p.cost = r->sessionCost;
    p.finalScores = r->limbScores;
    p.worstLimb = worstLimb(r->limbScores);
    for (std::size_t limb = 0; limb < kLimbCount; ++limb) {
      std::size_t graded = 0, good = 0;
      for (const LimbScores& z : r->live) {
        if (std::isnan(z[limb])) continue;
        ++graded;
        good += z[limb] >= kGoodLimb ? 1 : 0;
      }
      const float share = graded ? float(good) / float(graded) : 1.0f;
      if (share < p.liveGoodShare) {
        p.liveGoodShare = share;
        p.liveWorstLimb = limb;
      }
    }
    if (p.mistaken) {
      mistaken.push_back(p.cost);
      const bool moved =
          movedLimbs.empty() || std::ranges::find(movedLimbs, p.worstLimb) != movedLimbs.end();
      out.mistakesNamed = out.mistakesNamed && moved && p.finalScores[p.worstLimb] < kWrongLimb;
    } else {
      correct.push_back(p.cost);
      const bool allGood =
          std::ranges::all_of(p.finalScores, [](float z) { return z >= kGoodLimb; });
      out.correctAllGood = out.correctAllGood && allGood && p.liveGoodShare >= kLiveShare;
    }
    out.performances.push_back(p);
  }
  out.auc = areaUnderCurve(correct, mistaken);
  out.separated = !correct.empty() && !mistaken.empty() &&
                  *std::ranges::min_element(mistaken) > *std::ranges::max_element(correct);
  return out;
}

}  // namespace tandem::eval
