#pragma once
// The repetitions a person's own motion holds (SPEC §8): what the person repeats, found in their
// own pose trajectory (the limb directions repetitions.hpp counts) rather than against the
// expert's. The expert's count misses repetitions where the person moves other limbs than the
// expert, or in another way (both arms where the expert swings one), or does not come back to
// their start pose between repetitions; their own motion still repeats.
//  - The period: the first lag, from kOwnMinPeriodFrames to kOwnMaxPeriodFrames (and no more
//    than kOwnMaxPeriodShare of the recording, so that two periods fit), where the mean squared
//    pose difference (the difference function of de Cheveigne and Kawahara's YIN, eq. 6) over
//    twice the trajectory's variance is a local minimum below kOwnPeriodDistance (1: no more
//    alike than two poses drawn at random), and whose windows in the moving span go well beyond
//    the person's still noise (kOwnNoiseRange); the counter asks for no period shorter than
//    kOwnPeriodShare of the expert's repetition (repetitions.hpp).
//  - Matched: the person's first period, from a quarter period before they start to move
//    (further from their first pose than kOwnMoveShare of their furthest), is their template;
//    each lag where the trajectory's difference from it (over twice the variance) is below
//    kOwnMatchDistance and the smallest within half a period either side, its window holding
//    at least kOwnWindowShare of a period, is one repetition; one whose furthest pose from the
//    template's first is short of kOwnHalfShare of the median match's is a half repetition; a
//    last match the recording's end cuts short counts only where the person came back
//    (nearer their first pose than kOwnReturnShare of the furthest).
//  - Spanned: the periods in the span from where the person starts to move to where they stop
//    (further from their last pose than kOwnMoveShare of the furthest from it), with up to
//    kOwnRestShare of a period of rest allowed at its ends, less the half repetitions.
// Constants chosen on UI-PRMD subjects 1-2 among those that keep every virtual count exact
// (doc/tuning.md "Repetitions").
// \context configure() allocates; push() per frame and repeats() at the session's end allocate
// nothing and never throw. repeats() costs about frames x period x 20 pose differences (a
// three-minute session of 3 s repetitions: a few hundred million multiply-adds, once).

#include <cstddef>
#include <span>
#include <vector>

#include "core/features.hpp"

namespace tandem {

inline constexpr std::size_t kOwnMinPeriodFrames = 15;   // half a second
inline constexpr std::size_t kOwnMaxPeriodFrames = 600;  // twenty seconds
inline constexpr float kOwnMaxPeriodShare = 0.6f;
inline constexpr float kOwnPeriodDistance = 0.9f;
inline constexpr float kOwnMatchDistance = 1.3f;
inline constexpr float kOwnRestShare = 0.75f;
inline constexpr float kOwnMoveShare = 0.3f;
inline constexpr float kOwnWindowShare = 0.75f;
inline constexpr float kOwnHalfShare = 0.6f;  // as the expert's count's kHalfShare
// Half-way back: a recording that ends further than this share of the furthest from the start
// pose ends in a repetition not done (not matched).
inline constexpr float kOwnReturnShare = 0.5f;
// The tracker's jitter through a held pose repeats too: a period's windows must go, at the
// median, kOwnNoiseRange times further than the person's still noise, the kOwnStillShare
// quantile of the distance between poses kOwnStillLagFrames apart. The largest share that
// changes no UI-PRMD count of subjects 1-2 (4 misses periods of m08; doc/tuning.md).
inline constexpr float kOwnNoiseRange = 3.0f;
inline constexpr float kOwnStillShare = 0.25f;
inline constexpr std::size_t kOwnStillLagFrames = 5;
// Three minutes at 30 Hz are kept; a longer session's own motion is not read (repeats() finds
// none).
inline constexpr std::size_t kOwnMotionFrames = 5400;

struct OwnRepeats {
  std::size_t period = 0;   // frames; 0: no clear period (then no count)
  std::size_t count = 0;    // whole repetitions matched
  std::size_t spanned = 0;  // whole periods in the moving span
  float furthest = 0;       // the furthest pose from the first (norm over the limbs)
};

class OwnMotion {
 public:
  void configure(std::size_t maxFrames);
  void reset() noexcept;
  // One pose: the limb directions that count (the others zero).
  void push(const JointDirections& pose) noexcept;
  // underWay: the motion may go on (a live tally of a session still running): a repetition
  // is one whose whole period is in, matched or spanned (no kOwnRestShare allowance, no last
  // match cut short by the end: the person is still under way).
  // shortestPeriod: no period is shorter (frames; at least kOwnMinPeriodFrames).
  OwnRepeats repeats(bool underWay = false,
                     std::size_t shortestPeriod = kOwnMinPeriodFrames) noexcept;
  // The frames where the whole repetitions the last repeats() matched begin (OwnRepeats::count
  // of them), each one period long (cut short by the recording's end): where their ranges of
  // motion are read.
  std::span<const std::size_t> wholeStarts() const noexcept {
    return std::span(starts_).first(wholes_);
  }

 private:
  float variance() const noexcept;
  float lagDistance(std::size_t lag) const noexcept;  // mean squared difference at a lag
  float stillNoise() noexcept;  // uses scratch_
  float typicalRange(std::size_t period, std::size_t onset, std::size_t offset) noexcept;  // sorted_
  float matchDistance(std::size_t from, std::size_t at, std::size_t period) const noexcept;

  std::vector<JointDirections> poses_;  // capacity from configure()
  std::vector<float> scratch_;           // per lag or frame, sized by configure()
  std::vector<float> reach_, sorted_;    // per match, sized by configure()
  std::vector<std::size_t> starts_;      // per match, sized by configure()
  std::size_t wholes_ = 0;               // of starts_, the whole repetitions' (first wholes_)
  bool overflow_ = false;
};

}  // namespace tandem
