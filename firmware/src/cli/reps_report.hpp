#pragma once
// What `tandem eval reps` prints (eval/reps_eval.hpp's figures) as a table or JSON, and whether
// the checks pass: virtual people, every count exact and every worked angle's range within
// kSkeletonRangeToleranceDeg (from the sensors' skeletons) or kDepthRangeToleranceDeg (from
// depth through the tracker); repeated recordings, >= 95 % counted right on the subjects left out.

#include <vector>

#include "eval/reps_eval.hpp"

namespace tandem::cli {

inline constexpr float kSkeletonRangeToleranceDeg = 5.0f;
inline constexpr float kDepthRangeToleranceDeg = 8.0f;

bool printVirtualReps(const std::vector<eval::VirtualRepGroup>& groups, float toleranceDeg,
                      bool json);
// wrong: also list each sequence counted wrong, with what the expert's count and the person's
// own motion read.
bool printRepeatedRecordings(const std::vector<eval::SequenceCount>& sequences, bool json,
                             bool wrong = false);

}  // namespace tandem::cli
