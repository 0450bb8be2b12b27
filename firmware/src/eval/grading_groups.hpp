#pragma once
// The grading evaluation's groups (SPEC §13 "Grading"; paper III-B), both methods on the same
// performances, each a GroupResult (eval/grading_eval.hpp):
//  - virtual people (drivers/virtual, SDK-like skeletons of the front sensor) of several
//    statures, tempos and a few degrees of trunk lean, each exercise correct and with its
//    mistake, against a simulated expert (1.80 m);
//  - a labelled folder, DIR/correct/* and DIR/incorrect/*: the first correct file (by name) is
//    the expert.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "eval/grading_eval.hpp"
#include "virtual_kinect/motion.hpp"

namespace tandem::eval {

// Every performance graded against the expert by the paper's method and the product's; ups: each
// performance's up in its sensor's frame (the product method's), nullopt where unknown.
Result<GroupResult> gradeGroup(std::string name, const std::vector<Skeleton>& expert,
                               std::optional<Vec3> expertUp,
                               const std::vector<std::pair<std::string, bool>>& labels,
                               const std::vector<std::vector<Skeleton>>& performances,
                               const std::vector<std::optional<Vec3>>& ups,
                               std::vector<std::size_t> movedLimbs, std::size_t window);

// people virtual people per exercise (or only one exercise), each correct and mistaken; quiet:
// no progress line per exercise on standard error.
Result<std::vector<GroupResult>> gradeVirtualPeople(std::size_t people, std::size_t window,
                                                    std::optional<virt::Exercise> only,
                                                    bool quiet);

bool isLabelledFolder(const std::filesystem::path& dir);
Result<std::vector<GroupResult>> gradeLabelledFolder(const std::filesystem::path& dir,
                                                     std::size_t window);

}  // namespace tandem::eval
