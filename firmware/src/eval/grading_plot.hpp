#pragma once
// `tandem eval grading --plot`: the session costs of every group drawn with the kiosk's renderer
// (off-screen, PNG): one row per group and method, correct performances as blue discs, mistaken
// ones as orange discs, on an axis from 0 to the row's largest cost.

#include <string>
#include <vector>

#include "core/result.hpp"
#include "eval/grading_eval.hpp"

namespace tandem::eval {

Result<void> plotCosts(const std::vector<GroupResult>& groups, const std::string& pngPath);

}  // namespace tandem::eval
