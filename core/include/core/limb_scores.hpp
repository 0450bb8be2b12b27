#pragma once
// Limb scores (SPEC §7; paper eq. 6): for the limb of joint i and its parent j,
//   Z_ij = exp(-(nu_i D_i + nu_j D_j) / 2),  D = 0 for the root,
// 1 for a perfect limb, towards 0 for a wrong one. nu is the sensitivity per joint, stored per
// routine (paperSensitivity(), defaultSensitivity()). The session cost is the sum over joints of
// D_i (lower is better).

#include <array>

#include "core/idtw.hpp"

namespace tandem {

using LimbScores = std::array<float, kLimbCount>;    // index: limb (child joint - 1)
using Sensitivity = std::array<float, kJointCount>;  // nu per joint

// The paper's (SPEC §7): 10 above the hips, 30 for the hips and below. The Paper method's.
Sensitivity paperSensitivity() noexcept;

// The product's default (SPEC §7.1: nu the routine's strictness, defaults chosen from
// measurements): 30 for the body's axis (the lower and upper spine) as for the hips and below,
// 10 for the head and the arms. nu should be inversely as large as what correct performances by
// other people cost a feature, and correct people's trunks cost as little as their legs
// (doc/tuning.md "Grading").
Sensitivity defaultSensitivity() noexcept;

void limbScores(const JointCosts& d, const Sensitivity& nu, LimbScores& out) noexcept;

float sessionCost(const JointCosts& d) noexcept;

// The limb with the lowest score (the one to work on first).
std::size_t worstLimb(const LimbScores& z) noexcept;

}  // namespace tandem
