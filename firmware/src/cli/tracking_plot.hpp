#pragma once
// The per-joint error plot of `tandem eval tracking --plot`: one sensor against two, bars drawn by
// the project's renderer off-screen, written as PNG.

#include <array>
#include <string>

#include "core/joints.hpp"
#include "core/result.hpp"

namespace tandem::cli {

Result<void> plotJointErrors(const std::string& path, const std::array<float, kJointCount>& single,
                             const std::array<float, kJointCount>& fused);

}  // namespace tandem::cli
