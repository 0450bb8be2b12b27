#pragma once
// The figures of `tandem eval grading` as a table or JSON on standard output: the groups of
// virtual people or of a labelled folder (eval/grading_groups.hpp), and the real sets'
// (eval/real_grading.hpp).

#include <vector>

#include "eval/grading_eval.hpp"
#include "eval/real_grading.hpp"

namespace tandem::cli {

void printGroups(const std::vector<eval::GroupResult>& groups, bool json);
void printRealGrading(const std::vector<eval::ExerciseFigures>& figures,
                      const std::vector<eval::GradedGroup>& graded,
                      const eval::SubjectSplit& split, bool json);

}  // namespace tandem::cli
