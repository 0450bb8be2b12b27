#include "cli/grading_report.hpp"

#include <cstdio>
#include <string>

#include "cli/json.hpp"

namespace tandem::cli {
namespace {

using eval::GroupResult;

std::string limbStr(std::size_t limb) {
  return std::string(limbName(limb));
}

void printText(const std::vector<GroupResult>& groups) {
  for (const GroupResult& g : groups) {
    std::printf("\n== %s ==\n", g.name.c_str());
    for (const auto* m : {&g.paper, &g.product}) {
      const bool product = m == &g.product;
      std::printf("  %s method: AUC %.3f, %s; correct all limbs >= %.1f: %s; mistakes named: %s\n",
                  product ? "product" : "paper  ", double(m->auc),
                  m->separated ? "every mistake costs more" : "NOT separated",
                  double(eval::kGoodLimb), m->correctAllGood ? "yes" : "NO",
                  m->mistakesNamed ? "yes" : "NO");
      for (const eval::Performance& p : m->performances) {
        std::printf("    %-9s %-44s cost %8.4f  worst %-16s Z %.2f  live>=%.1f %5.1f%% (%s)\n",
                    p.mistaken ? "mistaken" : "correct", p.who.c_str(), double(p.cost),
                    limbStr(p.worstLimb).c_str(), double(p.finalScores[p.worstLimb]),
                    double(eval::kGoodLimb), 100.0 * double(p.liveGoodShare),
                    limbStr(p.liveWorstLimb).c_str());
      }
    }
  }
  std::printf("\n%-16s %9s %9s   %s\n", "", "AUC paper", "product", "product checks");
  for (const GroupResult& g : groups) {
    std::printf("%-16s %9.3f %9.3f   separated %s, correct good %s, mistakes named %s\n",
                g.name.c_str(), double(g.paper.auc), double(g.product.auc),
                g.product.separated ? "yes" : "NO", g.product.correctAllGood ? "yes" : "NO",
                g.product.mistakesNamed ? "yes" : "NO");
  }
}

void printJson(const std::vector<GroupResult>& groups) {
  JsonWriter j;
  j.beginObject().key("groups").beginArray();
  for (const GroupResult& g : groups) {
    j.beginObject().key("name").value(g.name).key("moved_limbs").beginArray();
    for (std::size_t l : g.movedLimbs) j.value(limbName(l));
    j.endArray();
    for (const auto* m : {&g.paper, &g.product}) {
      j.key(m == &g.paper ? "paper" : "product").beginObject();
      j.key("auc").value(double(m->auc)).key("separated").value(m->separated ? "yes" : "no");
      j.key("correct_all_good").value(m->correctAllGood ? "yes" : "no");
      j.key("mistakes_named").value(m->mistakesNamed ? "yes" : "no");
      j.key("performances").beginArray();
      for (const eval::Performance& p : m->performances) {
        j.beginObject().key("who").value(p.who).key("mistaken").value(p.mistaken ? 1 : 0);
        j.key("cost").value(double(p.cost)).key("worst_limb").value(limbName(p.worstLimb));
        j.key("worst_score").value(double(p.finalScores[p.worstLimb]));
        j.key("live_good_share").value(double(p.liveGoodShare));
        j.key("limbs").beginObject();
        for (std::size_t k = 0; k < kLimbCount; ++k)
          j.key(limbName(k)).value(double(p.finalScores[k]));
        j.endObject().endObject();
      }
      j.endArray().endObject();
    }
    j.endObject();
  }
  j.endArray().endObject();
  std::printf("%s\n", j.str().c_str());
}

void printRealText(const std::vector<eval::ExerciseFigures>& figures,
                   const std::vector<eval::GradedGroup>& graded, const eval::SubjectSplit& split) {
  std::printf("subjects: %s\n", split.describe().c_str());
  for (const eval::GradedGroup& g : graded) {
    if (g.group->set == eval::RealSet::Kimore) continue;
    std::printf("  %-8.*s %-10s %-4s AUC paper %.3f product %.3f\n",
                int(eval::realSetName(g.group->set).size()), eval::realSetName(g.group->set).data(),
                g.group->exercise.c_str(), g.group->expert.subject.c_str(),
                double(eval::groupAuc(g, GradingMethod::Paper)),
                double(eval::groupAuc(g, GradingMethod::Product)));
  }
  std::printf("\n%-8s %-10s | %-28s | %-28s\n", "set", "exercise", "paper", "product");
  for (const eval::ExerciseFigures& f : figures) {
    const auto set = eval::realSetName(f.set);
    if (f.set == eval::RealSet::Kimore) {
      std::printf("%-8.*s %-10s | -rho TS %5.2f PO %5.2f CF %5.2f | -rho TS %5.2f PO %5.2f CF %5.2f"
                  "  (%zu takes)\n",
                  int(set.size()), set.data(), f.exercise.c_str(), double(f.paperScored.rhoTotal),
                  double(f.paperScored.rhoPosture), double(f.paperScored.rhoGoal),
                  double(f.productScored.rhoTotal), double(f.productScored.rhoPosture),
                  double(f.productScored.rhoGoal), f.productScored.takes);
    } else {
      auto cell = [](const eval::LabelledFigures& l) {
        char b[64];
        std::snprintf(b, sizeof b, "AUC %.3f, %2zu/%-2zu more, %2zu sep", double(l.meanAuc),
                      l.ordered, l.groups, l.separated);
        return std::string(b);
      };
      const eval::ScoreFigures& s = f.scores;
      std::printf("%-8.*s %-10s | %-28s | %-28s | score: correct >= 85 %3zu/%-3zu (C_still %3zu, "
                  "above the takes' floor %3zu), mistaken < 60 %3zu/%-3zu (%3zu, %3zu)\n",
                  int(set.size()), set.data(), f.exercise.c_str(), cell(f.paperLabelled).c_str(),
                  cell(f.productLabelled).c_str(), s.correctExcellent, s.correct,
                  s.stillCorrectExcellent, s.floorCorrectExcellent, s.mistakenBelowGood, s.mistaken,
                  s.stillMistakenBelowGood, s.floorMistakenBelowGood);
    }
  }
}

void printRealJson(const std::vector<eval::ExerciseFigures>& figures,
                   const std::vector<eval::GradedGroup>& graded, const eval::SubjectSplit& split) {
  JsonWriter j;
  j.beginObject().key("subjects").value(split.describe()).key("exercises").beginArray();
  for (const eval::ExerciseFigures& f : figures) {
    j.beginObject().key("set").value(eval::realSetName(f.set)).key("exercise").value(f.exercise);
    for (int m = 0; m < 2; ++m) {
      j.key(m ? "product" : "paper").beginObject();
      if (f.set == eval::RealSet::Kimore) {
        const eval::ScoredFigures& s = m ? f.productScored : f.paperScored;
        j.key("takes").value(s.takes).key("rho_ts").value(double(s.rhoTotal));
        j.key("rho_po").value(double(s.rhoPosture)).key("rho_cf").value(double(s.rhoGoal));
      } else {
        const eval::LabelledFigures& l = m ? f.productLabelled : f.paperLabelled;
        j.key("groups").value(l.groups).key("mistaken_cost_more").value(l.ordered);
        j.key("separated").value(l.separated).key("mean_auc").value(double(l.meanAuc));
        if (m) {
          const eval::ScoreFigures& s = f.scores;
          j.key("correct").value(s.correct).key("correct_excellent").value(s.correctExcellent);
          j.key("mistaken").value(s.mistaken).key("mistaken_below_good").value(s.mistakenBelowGood);
          j.key("still_correct_excellent").value(s.stillCorrectExcellent);
          j.key("still_mistaken_below_good").value(s.stillMistakenBelowGood);
          j.key("floor_correct_excellent").value(s.floorCorrectExcellent);
          j.key("floor_mistaken_below_good").value(s.floorMistakenBelowGood);
        }
      }
      j.endObject();
    }
    j.endObject();
  }
  j.endArray().key("groups").beginArray();
  for (const eval::GradedGroup& g : graded) {
    j.beginObject().key("set").value(eval::realSetName(g.group->set));
    j.key("exercise").value(g.group->exercise).key("expert").value(g.group->expert.path.string());
    j.key("expert_takes").value(1 + g.group->moreExpertTakes.size());
    j.key("still_cost").value(double(g.stillCost)).key("take_spread").value(double(g.takeSpread));
    j.key("takes").beginArray();
    for (const eval::GradedTake& t : g.takes) {
      j.beginObject().key("file").value(t.take->path.filename().string());
      j.key("subject").value(t.take->subject);
      if (g.group->set == eval::RealSet::Kimore) {
        j.key("ts").value(double(t.take->scores.total));
      } else {
        j.key("mistaken").value(t.take->mistaken ? 1 : 0);
      }
      j.key("paper").value(double(t.paperCost)).key("product").value(double(t.productCost));
      j.key("score").value(static_cast<long long>(t.score));
      j.key("still_score").value(static_cast<long long>(t.stillScore));
      j.key("quality").beginObject();
      j.key("sparc").value(double(t.quality.sparc)).key("ldlj").value(double(t.quality.ldlj));
      j.key("peaks").value(double(t.quality.peaks));
      j.key("still_jitter").value(double(t.quality.stillJitter));
      j.endObject();
      j.key("product_joints").beginObject();
      for (std::size_t i = 1; i < kJointCount; ++i)
        j.key(jointName(i)).value(double(t.productJoints[i]));
      j.endObject();
      for (int m = 0; m < 2; ++m) {
        j.key(m ? "product_ranking" : "paper_ranking").beginObject();
        for (std::size_t i = 1; i < kJointCount; ++i)
          j.key(jointName(i)).value(double(m ? t.productRanking[i] : t.paperRanking[i]));
        j.endObject();
      }
      j.endObject();
    }
    j.endArray().endObject();
  }
  j.endArray().endObject();
  std::printf("%s\n", j.str().c_str());
}

}  // namespace

void printGroups(const std::vector<eval::GroupResult>& groups, bool json) {
  if (json) {
    printJson(groups);
  } else {
    printText(groups);
  }
}

void printRealGrading(const std::vector<eval::ExerciseFigures>& figures,
                      const std::vector<eval::GradedGroup>& graded,
                      const eval::SubjectSplit& split, bool json) {
  if (json) {
    printRealJson(figures, graded, split);
  } else {
    printRealText(figures, graded, split);
  }
}

}  // namespace tandem::cli
