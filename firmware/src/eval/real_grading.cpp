#include "eval/real_grading.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/coaching/session_score.hpp"
#include "eval/rank_stats.hpp"
#include "io/recording_input.hpp"

namespace tandem::eval {
namespace {

float costOf(const GradedTake& t, GradingMethod m) {
  return m == GradingMethod::Paper ? t.paperCost : t.productCost;
}

LabelledFigures labelled(const std::vector<const GradedGroup*>& groups, GradingMethod m) {
  LabelledFigures f;
  double sum = 0;
  for (const GradedGroup* g : groups) {
    std::vector<float> correct, mistaken;
    for (const GradedTake& t : g->takes) (t.take->mistaken ? mistaken : correct).push_back(costOf(t, m));
    const float auc = areaUnderCurve(correct, mistaken);
    if (std::isnan(auc)) continue;
    ++f.groups;
    sum += double(auc);
    const auto mean = [](const std::vector<float>& v) {
      double total = 0;
      for (float x : v) total += double(x);
      return total / double(v.size());
    };
    f.ordered += mean(mistaken) > mean(correct) ? 1 : 0;
    f.separated += *std::ranges::min_element(mistaken) > *std::ranges::max_element(correct) ? 1 : 0;
  }
  f.meanAuc = f.groups ? float(sum / double(f.groups)) : std::nanf("");
  return f;
}

ScoreFigures scoreFigures(const std::vector<const GradedGroup*>& groups) {
  ScoreFigures f;
  for (const GradedGroup* g : groups) {
    for (const GradedTake& t : g->takes) {
      if (t.take->mistaken) {
        ++f.mistaken;
        f.mistakenBelowGood += t.score < coaching::kGoodFrom ? 1 : 0;
        f.stillMistakenBelowGood += t.stillScore < coaching::kGoodFrom ? 1 : 0;
        f.floorMistakenBelowGood += t.floorScore < coaching::kGoodFrom ? 1 : 0;
      } else {
        ++f.correct;
        f.correctExcellent += t.score >= coaching::kExcellentFrom ? 1 : 0;
        f.stillCorrectExcellent += t.stillScore >= coaching::kExcellentFrom ? 1 : 0;
        f.floorCorrectExcellent += t.floorScore >= coaching::kExcellentFrom ? 1 : 0;
      }
    }
  }
  return f;
}

ScoredFigures scored(const GradedGroup& g, GradingMethod m) {
  ScoredFigures f;
  std::vector<float> cost, ts, po, cf;
  for (const GradedTake& t : g.takes) {
    cost.push_back(-costOf(t, m));
    ts.push_back(t.take->scores.total);
    po.push_back(t.take->scores.posture);
    cf.push_back(t.take->scores.goal);
  }
  f.takes = cost.size();
  f.rhoTotal = spearman(cost, ts);
  f.rhoPosture = spearman(cost, po);
  f.rhoGoal = spearman(cost, cf);
  return f;
}

std::vector<const RealTake*> expertTakes(const RealGroup& g) {
  std::vector<const RealTake*> out{&g.expert};
  for (const RealTake& t : g.moreExpertTakes) out.push_back(&t);
  return out;
}

}  // namespace

float groupAuc(const GradedGroup& g, GradingMethod method) {
  std::vector<float> correct, mistaken;
  for (const GradedTake& t : g.takes)
    (t.take->mistaken ? mistaken : correct).push_back(costOf(t, method));
  return areaUnderCurve(correct, mistaken);
}

Result<std::vector<GradedGroup>> gradeRealGroups(const std::vector<RealGroup>& groups,
                                                 const SubjectSplit& subjects, std::size_t window,
                                                 bool progress) {
  std::vector<GradedGroup> out;
  for (const RealGroup& g : groups) {
    GradedGroup graded;
    graded.group = &g;
    if (std::ranges::none_of(g.takes, [&](const RealTake& t) { return subjects.keeps(t); }))
      continue;
    if (progress) {
      std::fprintf(stderr, "%.*s %s %s ...\n", int(realSetName(g.set).size()),
                   realSetName(g.set).data(), g.exercise.c_str(), g.expert.subject.c_str());
    }
    std::vector<std::vector<Skeleton>> experts;
    for (const RealTake* e : expertTakes(g)) {
      auto r = io::loadRecording(e->path.string(), std::nullopt);
      if (!r) return std::unexpected(r.error());
      experts.push_back(std::move(*r));
    }
    // The score's yardsticks (the product's sensitivities, as the grading below).
    auto still = coaching::stillCost(experts.front(), defaultSensitivity());
    if (!still) return fail(still.error().code, g.expert.path.string() + ": " + still.error().message);
    graded.stillCost = *still;
    if (experts.size() > 1) {
      auto spread = coaching::takeSpread(experts, defaultSensitivity());
      if (!spread)
        return fail(spread.error().code, g.expert.path.string() + ": " + spread.error().message);
      graded.takeSpread = *spread;
      auto floor = coaching::takeFloor(experts, defaultSensitivity());
      if (!floor)
        return fail(floor.error().code, g.expert.path.string() + ": " + floor.error().message);
      graded.takeFloor = *floor;
    }
    const float yardstick = coaching::yardstickOf(graded.stillCost, graded.takeSpread);
    for (const RealTake& t : g.takes) {
      if (!subjects.keeps(t)) continue;
      auto user = io::loadRecording(t.path.string(), std::nullopt);
      if (!user) return std::unexpected(user.error());
      GradedTake r;
      r.take = &t;
      r.quality = qualityAgainstExpert(experts.front(), *user);
      for (GradingMethod m : {GradingMethod::Paper, GradingMethod::Product}) {
        GradingOptions o;
        o.window = window;
        o.method = m;
        o.nu = m == GradingMethod::Paper ? paperSensitivity() : defaultSensitivity();
        auto cost = gradeAgainstTakes(experts, *user, o);
        if (!cost) return fail(cost.error().code, t.path.string() + ": " + cost.error().message);
        (m == GradingMethod::Paper ? r.paperCost : r.productCost) = cost->sessionCost;
        if (m == GradingMethod::Product) r.productJoints = cost->jointCosts;
        (m == GradingMethod::Paper ? r.paperRanking : r.productRanking) = cost->rankingCosts;
      }
      r.score = coaching::sessionScore(r.productCost, yardstick);
      r.stillScore = coaching::sessionScore(r.productCost, graded.stillCost);
      r.floorScore = coaching::sessionScore(
          coaching::costAboveFloor(r.productRanking, graded.takeFloor), yardstick);
      graded.takes.push_back(r);
    }
    out.push_back(std::move(graded));
  }
  return out;
}

std::vector<ExerciseFigures> realFigures(const std::vector<GradedGroup>& graded) {
  std::vector<ExerciseFigures> out;
  for (RealSet set : {RealSet::UiPrmd, RealSet::Irds, RealSet::Kimore}) {
    std::vector<std::string> exercises;
    for (const GradedGroup& g : graded) {
      if (g.group->set == set && std::ranges::find(exercises, g.group->exercise) == exercises.end())
        exercises.push_back(g.group->exercise);
    }
    if (exercises.empty()) continue;
    std::vector<const GradedGroup*> all;
    ExerciseFigures pooled;
    pooled.set = set;
    pooled.exercise = "pooled";
    double rho[2][3] = {};
    for (const std::string& e : exercises) {
      std::vector<const GradedGroup*> these;
      for (const GradedGroup& g : graded)
        if (g.group->set == set && g.group->exercise == e) these.push_back(&g);
      all.insert(all.end(), these.begin(), these.end());
      ExerciseFigures f;
      f.set = set;
      f.exercise = e;
      if (set == RealSet::Kimore) {
        f.paperScored = scored(*these.front(), GradingMethod::Paper);
        f.productScored = scored(*these.front(), GradingMethod::Product);
        for (int m = 0; m < 2; ++m) {
          const ScoredFigures& s = m ? f.productScored : f.paperScored;
          rho[m][0] += double(s.rhoTotal);
          rho[m][1] += double(s.rhoPosture);
          rho[m][2] += double(s.rhoGoal);
          (m ? pooled.productScored : pooled.paperScored).takes += s.takes;
        }
      } else {
        f.paperLabelled = labelled(these, GradingMethod::Paper);
        f.productLabelled = labelled(these, GradingMethod::Product);
        f.scores = scoreFigures(these);
      }
      out.push_back(std::move(f));
    }
    if (set == RealSet::Kimore) {
      const double n = double(exercises.size());
      for (int m = 0; m < 2; ++m) {
        ScoredFigures& s = m ? pooled.productScored : pooled.paperScored;
        s.rhoTotal = float(rho[m][0] / n);
        s.rhoPosture = float(rho[m][1] / n);
        s.rhoGoal = float(rho[m][2] / n);
      }
    } else {
      pooled.paperLabelled = labelled(all, GradingMethod::Paper);
      pooled.productLabelled = labelled(all, GradingMethod::Product);
      pooled.scores = scoreFigures(all);
    }
    out.push_back(std::move(pooled));
  }
  return out;
}

}  // namespace tandem::eval
