#pragma once
// A score people understand (SPEC §7.2): 0-100 from the session cost (SPEC §7.1's closed,
// ranking cost; lower is better) by a mapping tied to the routine.
//
// The mapping: score = 100 * 2^(-(cost / c50)^4), c50 = kHalfScoreShare * C_still.
//  - 100 at cost 0: the expert's own second take costs about 0 (the grading's dead zones take
//    its noise and a range of motion a tenth off), so it scores about 100;
//  - C_still, the routine's own yardstick: the session cost of standing still in the routine's
//    start pose for its whole length (the movement left out entirely), graded as a session is.
//    It grows with how much the routine moves and how many limbs move, so that a session is
//    placed by how far it is from the expert against how far standing still is;
//  - c50, the cost that scores 50: kHalfScoreShare of C_still. The fourth power keeps the score
//    flat near 100 over the spread of correct people and steep where mistakes begin (85 at
//    0.70 c50, 60 at 0.93 c50).
// Chosen on virtual people 2-4 of `tandem demo` (bar curl, marching, vertical press, horse
// stance, correct and mistaken): the tightest is marching, whose correct performances cost up to
// 0.091 C_still and mistaken ones from 0.149 C_still (bar curl: 0.021 and 0.298) with the
// ranking of grading.hpp (kStillLimbRankWeight, kAxisSwayWeight; chosen before the legs' own
// kStillLegRankWeight); kHalfScoreShare lies in the
// middle of the 0.130-0.160 that separates them (correct >= 85, mistaken < 60). Reported on
// people 5 and 6 (README).
// Where the routine holds several takes of the expert, the yardstick is also read from them: on
// real people a correct performance costs from 0.02 to 0.71 C_still by movement (UI-PRMD), so
// standing still alone places correct people anywhere from Excellent to Keep practising. The
// takes' spread S is what a correct performance may cost: each take graded against the others
// (as a session is against the routine: the mean over them), the largest of those costs, and
// S / kSpreadShare the c50 it alone would give (the farthest take at 99). S from a few takes is a
// noisy estimate and C_still ignores how repeatable the movement is, so c50 is the geometric mean
// of the two (an equal say in the log), and the takes only widen it, never narrow it (an expert
// who repeats a movement exactly does not make the score stricter than one take would):
//   c50 = sqrt(kHalfScoreShare C_still * max(kHalfScoreShare C_still, S / kSpreadShare)).
// One take: C_still alone, as before. kSpreadShare chosen on UI-PRMD's odd subjects, reported on
// the even ones (doc/tuning.md "Grading").
// Through the body tracker: the box's own tracker adds its errors to every joint it sees, the
// expert's as much as anybody's, so a session seen through it is measured above the tracker's
// floor F, never against the noiseless routine. F per joint is what the expert's own
// performance costs in that joint's term of the session cost when it is seen as the session is
// seen, graded against the routine; what the score maps is the session's cost above it,
//   C_above = sum_j sqrt(max(0, R_j^2 - F_j^2))   (R_j: the session cost's terms, SPEC §7.1),
// in place of the session cost: score = 100 * 2^(-(C_above / c50)^4), c50 as above. Per joint,
// because the tracker's floor lies in a few joints (marching's arms, horse stance's right
// forearm: doc/tuning.md "Coaching") while a mistake costs in others (the thighs), and the sum
// of the two hides a mistake under a floor many times its size. In quadrature, because the
// tracker's error and the person's own are independent: a joint's cost is a mean distance
// between directions, and two independent errors e and f put it near sqrt(e^2 + f^2), so the
// person's share is sqrt(R^2 - F^2) (what the same session would cost on skeletons); taken off
// linearly, R - F, the floor would also take its own size off a mistake in the same joint (the
// bar curl's swinging forearms).
// Which floor (scoreFloor()): a session from skeletons (a skeleton-level source: no tracker of
// the box's between the person and the grading) against the noiseless one, F = 0, so that its
// score is the mapping above unchanged; a session through the box's tracker against the floor
// the routine carries (Routine::trackerFloor: its expert seen through the box's depth sensors,
// measured when the routine was made), or, where it carries none, its takes' own floor (each
// take graded against the others, per joint the mean over the takes; zero for one take): a
// routine recorded through the box was seen by the same tracker, so its takes' spread per joint
// already holds what the tracker adds.
// The word: "Excellent" from kExcellentFrom, "Good" from kGoodFrom, else "Keep practising".
// \context any thread; stillCost() and scoreYardstick() at configure (they allocate and grade
// whole sessions).

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "core/limb_scores.hpp"
#include "core/result.hpp"
#include "core/routine.hpp"
#include "core/skeleton.hpp"

namespace tandem::coaching {

inline constexpr float kHalfScoreShare = 0.145f;
inline constexpr float kSpreadShare = 0.3f;
inline constexpr int kExcellentFrom = 85;
inline constexpr int kGoodFrom = 60;

// The session cost of holding the routine's first frame still for the routine's length (the
// product's grading with the routine's sensitivities, full width).
Result<float> stillCost(std::span<const Skeleton> routineFrames, const Sensitivity& nu);

// The largest over the takes of a take's session cost against the nearest of the others (the
// product's grading with nu, in a band of kSpreadWindow expert frames: two takes of one expert
// keep one timing, and at full width the K (K - 1) gradings of three 3-minute takes would cost
// seconds each when the kiosk starts); BadInput with fewer than two takes.
inline constexpr std::size_t kSpreadWindow = 121;
Result<float> takeSpread(std::span<const std::vector<Skeleton>> takes, const Sensitivity& nu);

// The routine's yardstick for sessionScore() (what it scales kHalfScoreShare by): C_still of the
// first take, or with several takes sqrt(C_still * max(C_still, takeSpread() / (kSpreadShare *
// kHalfScoreShare))), the geometric mean above.
Result<float> scoreYardstick(std::span<const std::vector<Skeleton>> takes, const Sensitivity& nu);
Result<float> scoreYardstick(const Routine& routine);
// The same from C_still and the spread (0: one take).
float yardstickOf(float stillCost, float takeSpread) noexcept;

// Each take graded against the others (as takeSpread() grades them), per joint the mean over the
// takes of the session cost's terms; all zero for one take.
Result<JointCosts> takeFloor(std::span<const std::vector<Skeleton>> takes, const Sensitivity& nu);

// How a session's skeletons were made: a skeleton-level source's own, or the box's body tracker
// from depth images.
enum class SessionSource : std::uint8_t { Skeletons, Tracker };

// The floor a session from `source` is measured above (the rule above).
Result<JointCosts> scoreFloor(const Routine& routine, SessionSource source);

// sum_j sqrt(max(0, R_j^2 - F_j^2)) over the joints the session cost sums (the pelvis once).
float costAboveFloor(const JointCosts& rankingCosts, const JointCosts& floor) noexcept;

// 0..100 (rounded); a non-finite cost or scale scores 0. stillCostOfRoutine: the routine's
// yardstick (stillCost(), or scoreYardstick() where the routine holds several takes).
int sessionScore(float sessionCost, float stillCostOfRoutine) noexcept;

std::string_view scoreWord(int score) noexcept;

}  // namespace tandem::coaching
