#pragma once
// A score people understand (SPEC §7.2): 0-100 from the session cost (SPEC §7.1's closed,
// ranking cost; lower is better) by a mapping tied to the routine.
//
// The mapping: score = 100 * 2^(-(cost / c50)^2), c50 = kHalfScoreShare * C_still.
//  - 100 at cost 0: the expert's own second take costs about 0 (the grading's dead zones take
//    its noise and a range of motion a tenth off), so it scores about 100;
//  - C_still, the routine's own yardstick: the session cost of standing still in the routine's
//    start pose for its whole length (the movement left out entirely), graded as a session is.
//    It grows with how much the routine moves and how many limbs move, so a mistake in a routine
//    that moves a lot (bar curl) and one in a routine that moves little (marching) are placed on
//    the same scale: a session that is half as far from the expert as standing still scores the
//    same in both;
//  - the square in the exponent keeps the score flat near 100 for the small costs of correct
//    people (a correct performer by another person loses points slowly) and steep where
//    mistakes begin.
// The word: "Excellent" from kExcellentFrom, "Good" from kGoodFrom, else "Keep practising".
// \context any thread; stillCost() at configure (it allocates and grades a whole session).

#include <span>
#include <string_view>

#include "core/limb_scores.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace tandem::coaching {

inline constexpr float kHalfScoreShare = 0.5f;
inline constexpr int kExcellentFrom = 85;
inline constexpr int kGoodFrom = 60;

// The session cost of holding the routine's first frame still for the routine's length (the
// product's grading with the routine's sensitivities, full width).
Result<float> stillCost(std::span<const Skeleton> routineFrames, const Sensitivity& nu);

// 0..100 (rounded); a non-finite cost or scale scores 0.
int sessionScore(float sessionCost, float stillCostOfRoutine) noexcept;

std::string_view scoreWord(int score) noexcept;

}  // namespace tandem::coaching
