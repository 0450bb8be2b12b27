#pragma once
// A session's repetitions and range of motion (SPEC §8), as the loop counts them
// (core/repetitions.hpp) and the database keeps them: a fixed-size, trivially copyable value.
//  - counted of target repetitions; target 0: the routine's expert does not repeat a movement (or
//    the session was stored before repetitions were counted), and nothing here is known;
//  - per motion angle (core/range_of_motion.hpp), the mean range the person reached over the
//    counted repetitions and the expert's, in degrees; NaN where the routine does not work that
//    angle (its target is below kWorkedRangeDeg);
//  - the main angle: the worked one of the largest target, the one the result screen names;
//  - per counted repetition (the first kRepetitionsKept; more are counted and in the mean), the
//    range reached per angle, NaN where not worked; none kept in a session stored before they
//    were (kept 0 of a known count).

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "core/range_of_motion.hpp"

namespace tandem::store {

inline constexpr std::size_t kRepetitionsKept = 32;

struct SessionReps {
  std::uint32_t counted = 0;
  std::uint32_t target = 0;
  MotionAngles reached = undefinedAngles();
  MotionAngles rangeTarget = undefinedAngles();
  std::uint8_t mainAngle = 0;
  std::uint32_t kept = 0;  // repetitions in perRepetition, at most counted
  std::array<MotionAngles, kRepetitionsKept> perRepetition{};

  std::span<const MotionAngles> repetitions() const noexcept { return {perRepetition.data(), kept}; }
  bool known() const noexcept { return target > 0; }
  bool worked(std::size_t angle) const noexcept { return !std::isnan(rangeTarget[angle]); }
};

// Bit for bit in the angles (NaN, not worked, equals NaN), the kept repetitions only.
bool operator==(const SessionReps& a, const SessionReps& b);

}  // namespace tandem::store
