#pragma once
// Grading on real recordings (SPEC §13 "Grading"): every take of a group graded against the
// group's expert recording by both methods, and the figures per exercise and pooled:
//  - labelled sets (UI-PRMD, IntelliRehabDS): per group the AUC of the session costs (a mistaken
//    take costing more than a correct one) and whether every mistaken take costs more than every
//    correct one; per exercise and pooled, the mean AUC and how many groups have an AUC above
//    where the mistaken takes cost more on average;
//  - clinicians' scores (KIMORE): per exercise Spearman's rho between minus the session cost
//    and the total score TS, the posture score PO and the goal score CF; pooled, the mean over
//    the exercises.
//  - the 0-100 score of the product's cost (core/coaching/session_score.hpp) for labelled sets:
//    how many correct takes score Excellent (>= 85) and how many mistaken ones below Good (< 60),
//    with the routine's yardstick (scoreYardstick(): its takes' spread where it holds several)
//    and with the first take's C_still alone; and, as the box scores a session through its
//    tracker against a routine recorded through it (session_score.hpp: the recordings and the
//    takes come from one sensor's tracker), above the takes' floor (takeFloor()) with the
//    routine's yardstick.
//  - per take, its movement's quality against the expert's first take (movement_quality.hpp:
//    smoothness, hesitations, a still joint's jitter), for measurement: no cost uses it.
// Only the subjects the split keeps are graded; the expert recordings are kept in any case. A
// routine of several takes grades each recording against all of them: the session cost the mean
// over the takes, the limb scores the nearest take's (gradeAgainstTakes).

#include <string>
#include <vector>

#include "core/grading.hpp"
#include "eval/movement_quality.hpp"
#include "eval/real_sets.hpp"

namespace tandem::eval {

struct GradedTake {
  const RealTake* take = nullptr;
  float paperCost = 0, productCost = 0;
  JointCosts productJoints{};  // the product's D per joint
  JointCosts paperRanking{}, productRanking{};  // each method's session cost per joint
  int score = 0, stillScore = 0;  // the product's 0-100: the routine's yardstick, C_still alone
  int floorScore = 0;             // the routine's yardstick, above the takes' floor
  MovementQuality quality;        // against the expert's first take
};

// The scores of the correct and mistaken takes of some groups (labelled sets).
struct ScoreFigures {
  std::size_t correct = 0, mistaken = 0;
  std::size_t correctExcellent = 0, mistakenBelowGood = 0;            // the routine's yardstick
  std::size_t stillCorrectExcellent = 0, stillMistakenBelowGood = 0;  // C_still alone
  std::size_t floorCorrectExcellent = 0, floorMistakenBelowGood = 0;  // above the takes' floor
};

struct GradedGroup {
  const RealGroup* group = nullptr;
  std::vector<GradedTake> takes;
  float stillCost = 0, takeSpread = 0;  // the score's yardstick: C_still, the takes' spread
  JointCosts takeFloor{};               // the takes' floor (zero for one take)
};

// What one method gives over some groups.
struct LabelledFigures {
  std::size_t groups = 0;
  std::size_t ordered = 0;    // groups where the mistaken takes' mean cost is the higher
  std::size_t separated = 0;  // groups where every mistaken take costs more
  float meanAuc = 0;
};

struct ScoredFigures {
  std::size_t takes = 0;
  float rhoTotal = 0, rhoPosture = 0, rhoGoal = 0;  // of minus the session cost
};

struct ExerciseFigures {
  RealSet set = RealSet::UiPrmd;
  std::string exercise;  // "pooled" for a whole set
  LabelledFigures paperLabelled, productLabelled;
  ScoredFigures paperScored, productScored;
  ScoreFigures scores;
};

Result<std::vector<GradedGroup>> gradeRealGroups(const std::vector<RealGroup>& groups,
                                                 const SubjectSplit& subjects, std::size_t window,
                                                 bool progress);

// A group's AUC (labelled sets); NaN without both labels.
float groupAuc(const GradedGroup& g, GradingMethod method);

// Per exercise in the order found, each set followed by its pooled row.
std::vector<ExerciseFigures> realFigures(const std::vector<GradedGroup>& graded);

}  // namespace tandem::eval
