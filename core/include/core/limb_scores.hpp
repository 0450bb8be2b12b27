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
// 10 for the head and the arms. Why the axis joins the strict group: nu should be inversely as
// large as what correct performances by other people cost a feature, so that a correct performer
// sees the same colour on every limb. Measured with `tandem eval grading` (the product's
// features and dead zones; persons 2-6, six exercises, correct performances), the largest D per
// feature: lower spine 0.0008 and upper spine 0.0042, like the pelvis and legs (0.0010-0.0072),
// against the arms' 0.006-0.028 and the head's 0.044 (people carry their head and arms in their
// own way). At 10, a 14-degree backward lean at the top of a press ended at Z 0.43-0.49
// (yellow); at 30, at 0.19-0.21. On IntelliRehabDS's correct repetitions (real Kinect v2) the
// lowest trunk Z moves from 0.82 to 0.80 and no other limb changes. The legs stay at 30: at 40,
// the real correct repetitions' limbs below 0.6 went from 21 to 30 of 437 (real legs are noisier
// than the SDK-like jitter).
Sensitivity defaultSensitivity() noexcept;

void limbScores(const JointCosts& d, const Sensitivity& nu, LimbScores& out) noexcept;

float sessionCost(const JointCosts& d) noexcept;

// The limb with the lowest score (the one to work on first).
std::size_t worstLimb(const LimbScores& z) noexcept;

}  // namespace tandem
