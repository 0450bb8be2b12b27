#pragma once
// The quality of a movement that a warping path does not see, measured on the real recordings
// for the evaluation only (no cost uses it: doc/tuning.md "Measured and not kept: smoothness,
// hesitations and tremor"). Per far joint (head, wrists, ankles), its position relative to the
// hip centre, low-pass filtered at kQualityLowPassHz (a 30 Hz skeleton's jitter would dominate
// any jerk), cut into movements: runs where its speed exceeds kMovementSpeedShare of its 95th
// percentile, at least kMinMovementFrames long, through pauses of at most kLongestHesitationS (a
// hesitation stays inside its movement; a longer rest ends it). Per joint the median over its
// movements of
//  - SPARC, the spectral arc length of the speed profile (Balasubramanian et al. 2012, 2015:
//    adaptive cut-off at most 10 Hz, amplitude threshold 0.05, zero padding 4 levels): more
//    negative is less smooth;
//  - LDLJ, the log dimensionless jerk of the velocity (Balasubramanian et al. 2015, eq. 6);
//  - the speed peaks (movement units: a hesitation adds one);
// and the tremor, with the sensor's jitter, of a far joint the exercise keeps still: the RMS of
// its raw position above the low pass.

#include <cstddef>
#include <span>

#include "core/skeleton.hpp"

namespace tandem::eval {

inline constexpr float kQualityLowPassHz = 5.0f;  // second-order Butterworth, forward and back
inline constexpr float kMovementSpeedShare = 0.1f;
inline constexpr std::size_t kMinMovementFrames = 10;
inline constexpr float kLongestHesitationS = 0.5f;

// SPARC of one speed profile; 0 for a profile without any spectrum above the threshold.
float spectralArcLength(std::span<const float> speed, float sampleHz);
// LDLJ of one velocity profile: -ln((T^3 / v_peak^2) * integral |d2v/dt2|^2 dt).
float logDimensionlessJerk(std::span<const Vec3> velocity, float sampleHz);
// Local maxima whose prominence is at least a tenth of the profile's largest speed.
std::size_t speedPeaks(std::span<const float> speed);

// The user's figures against the expert's, each a log ratio (positive: worse than the expert),
// averaged over the far joints the expert moves (its path at least half the longest far joint's)
// or, for stillJitter, keeps still. SPARC: ln(SPARC_user / SPARC_expert); LDLJ: LDLJ_expert -
// LDLJ_user; peaks: ln of the ratio of the median peaks per movement. NaN where no far joint
// qualifies (no movement found, or no far joint kept still).
struct MovementQuality {
  float sparc = 0, ldlj = 0, peaks = 0, stillJitter = 0;
};
MovementQuality qualityAgainstExpert(std::span<const Skeleton> expert,
                                     std::span<const Skeleton> user);

}  // namespace tandem::eval
