#pragma once
// What `tandem eval reps` prints (eval/reps_eval.hpp's figures) as a table or JSON, and whether
// the checks pass: virtual people, every count exact and every worked angle's range within 5
// degrees; repeated recordings, >= 95 % counted right on the subjects left out.

#include <vector>

#include "eval/reps_eval.hpp"

namespace tandem::cli {

bool printVirtualReps(const std::vector<eval::VirtualRepGroup>& groups, bool json);
bool printRepeatedRecordings(const std::vector<eval::SequenceCount>& sequences, bool json);

}  // namespace tandem::cli
