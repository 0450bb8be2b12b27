#pragma once
// When the box says something during a session (SPEC §7.2): one cue at a time, only for an error
// that has lasted about a second, only while the limb is seen well, at most one new cue every few
// seconds, and praise when a step is done well. The words come from cue_rules.hpp.
//
// The constants, and why:
//  - kOffBelow: a limb is off when its live score (the grading's, with its 3 s forgetting) is
//    below the green stop (0.5) of the colour scale (SPEC §7); correct performers by other people
//    stay above 0.6 for at least 98.8 % of the frames (README, `tandem eval grading`), and with
//    the forgetting a mistake reaches the midpoint of green and yellow (0.375) only after 4-5 s,
//    too late in a 6 s marching routine;
//  - kOnsetUs (1 s): the error lasts this long before it is told: shorter is a jitter or the
//    warping path catching up, and a person cannot act on a cue for what is already over; and a
//    step is not praised where some limb was off this long in all, whether or not it could be
//    told (a swing shorter than a second each repetition, or a limb not seen well);
//  - kMinGapUs (4 s): no new cue within this of the last: the sentence takes 1-2 s to say and read,
//    and one repetition of the shipped exercises (3-5 s) to act on; a cue repeated at once is
//    nagging;
//  - kShowUs (3 s): a cue stays on the screen at least this long (read from 3 m away), and while
//    its error lasts;
//  - kFlickerUs (0.3 s): a candidate that disappears for less than this is the same error still;
//    and an error that moves within one arm, leg or trunk (between its segments, its directions
//    or one side and both) is one error: its second counts from when the chain went off, and the
//    most proximal segment named within the last second is told (a bar curl's swing tracked from
//    depth is named forward and moving, at one arm and at both, by turns, each for less than a
//    second: without this it was never told);
//  - the second is counted per arm, leg or trunk, over the frames its error shows (the limb the
//    grading scores worst, named at least kMinNamedDegrees off the expert and seen well), for as
//    long as the grading keeps some limb of it off: another limb scoring worse for a while, or a
//    frame where the pose is at the expert's again while the live score still remembers the
//    error, pauses the count and does not restart it; and the time the other side's arm or leg
//    showed the same kind of error while both stayed off counts with it, told for both sides.
//    Marching's knees not lifted (virtual people 2-6, skeletons) show off the expert's for
//    0.4-0.9 s of each lift only, while the warping path waits at the lift's start; the legs stay
//    off between the lifts and the worst limb turns from one leg to the other with the phase.
//    Counted on the frame's worst limb, or per leg alone, the knee's second was reached for 2 of
//    the 5 mistakes; over both legs for all 5 ("Lift your knees higher", 4.7-5.2 s), while the
//    correct marchers' legs show 0.1-0.6 s of errors of any kind per leg;
//  - praise is spoilt by the time some limb was off and showed its error, not by the live score
//    alone: after a moment's error the score takes up to 3 s to forget it, with the pose at the
//    expert's again (correct marchers on skeletons were off 1.5-1.8 s of each step so, and were
//    praised in 2 of 5 sessions); and it waits while some arm, leg or trunk whose error showed
//    is still off, whichever error is pending (a cue given sets the gap below for the next);
//  - no new correction once the warping path has reached the routine's last frames: the
//    movement is over and the result's advice says what to work on (tracked from depth, a
//    correct marcher's forearm, the tracker's, reached its second at the routine's end);
//  - kWarmUpUs (2 s): nothing is told in a session's first seconds, while the live scores are
//    a mean over a few frames and the person is still settling into the first movement (the
//    screen's former hint waited half a second for the same reason);
//  - the pace (the warping path's slope, expert frames per user frame over kPaceWindowFrames):
//    "Slow down" above kTooFastSlope, "Speed up a little" below kTooSlowSlope, judged only where
//    the matches of the whole window lie in a stretch the expert moves throughout, and on for
//    0.5 s past the newest (routine_motion.hpp: in a hold the open end's match waits and then
//    jumps, so its slope swings between 0 and 2 under a person at the right pace, and it waits
//    as well just before a hold) and in the routine's middle (the
//    open end waits at the start and stops at the end), and only where both halves of the window
//    are off the pace as well as the whole (a path that waited a second, then went on at the
//    expert's pace, is a person who set off late: correct virtual people were told "Speed up a
//    little" for it). The virtual people's tempo is 0.8-1.25
//    of the expert's with a warp of up to 0.15 of it on top, which a person at their own pace
//    does: the thresholds lie outside it;
//  - the head sits on the back: a neck off the way the upper back was named off earlier in the
//    session is named as the back (tracked from depth a lean shows at the neck first);
//  - the back before the limbs it carries: a back segment (or the neck the chain names as the
//    back's) that the grading calls off, above its floor and at least kMinNamedDegrees off the
//    expert's, is the frame's limb to name, however much lower an arm or a leg scores. A lean
//    turns every limb above it, and a coach straightens the trunk first. Brush knee's mistake
//    (the trunk 18 degrees forward of the expert's, the brushing elbow bent 77 degrees more) was
//    told "Straighten your left arm" first on skeletons, and at depth not at all where the
//    frame's worst limb, the tracker's right thigh, lay within its floor (doc/tuning.md
//    "Brush knee's lean told first");
//  - "moving when it should be still": the limb named is one the expert keeps still in this step
//    (routine_motion.hpp), and its direction spread over at least kMovingDegrees, and at least
//    its offset from the expert now, in the person's last kMotionWindowFrames: a swing, told as
//    such ("Keep your hips still") rather than by the direction it happens to point in. Only for
//    a limb the grading calls off: told of limbs that are not, correct virtual people (horse
//    stance, person 2) were told to keep an arm still three times in one session;
//  - the tracker's floor: seen through the box's body tracker, a limb is told only where its live
//    cost (the grading's, at the limb's far joint) is above what the tracker's own errors cost
//    the expert's performance in that joint at the matched frame (Routine::trackerLiveFloor:
//    the expert's own live cost through the tracker there, the highest over three draws of the
//    sensors' noise and the open end's lag on either side; a routine without one: the session's
//    floor, session_score.hpp scoreFloor()). Below it the error is as much the tracker's as the
//    person's: the expert seen through the tracker is off as much there, and so a limb within it
//    is not named for another's error either (the walk up an arm or leg passes over it; a
//    hand's forearm or a foot's shin within it names nothing). The session's floor is
//    a term of the ranking cost, which counts a still joint a tenth and leaves out the range
//    tolerance: against the live cost it let marching's pelvis through and muted its low knee
//    (doc/tuning.md "The floor per matched frame"). A Kinect reports a joint it cannot see as
//    Tracked often enough (the side sensor, which does not see a marcher's right leg, reports
//    the right ankle Tracked in 60 % of its frames, doc/tuning.md "Coaching") that the states
//    alone do not say a limb is seen well. From skeletons the floor is zero and nothing changes.
// \context reset() and setRoutine() at the start of a session; update() per graded frame from
// the frame loop (no allocation).

#include <array>
#include <cstdint>
#include <span>

#include "core/coaching/cue_rules.hpp"
#include "core/coaching/routine_motion.hpp"
#include "core/limb_scores.hpp"
#include "core/routine.hpp"

namespace tandem::coaching {

inline constexpr float kOffBelow = 0.5f;
inline constexpr std::int64_t kOnsetUs = 1'000'000;
inline constexpr std::int64_t kMinGapUs = 4'000'000;
inline constexpr std::int64_t kShowUs = 3'000'000;
inline constexpr std::int64_t kFlickerUs = 300'000;
inline constexpr std::int64_t kWarmUpUs = 2'000'000;
inline constexpr std::size_t kPaceWindowFrames = 60;
inline constexpr float kTooFastSlope = 1.6f;
inline constexpr float kTooSlowSlope = 0.5f;
inline constexpr std::size_t kMotionWindowFrames = 30;
inline constexpr float kMovingDegrees = 20.0f;
// Without steps in the routine, praise after this long without a correction.
inline constexpr std::int64_t kPraiseEveryUs = 10'000'000;

// What the grading says about one frame (all in the body frame).
struct CoachFrame {
  const Skeleton& user;
  const Skeleton& expert;        // the routine's frame at the warping path's match
  const LimbScores& liveScores;  // NaN: not graded yet
  std::size_t expertFrame = 0;   // the match
  std::int64_t nowUs = 0;
  const JointCosts* liveCosts = nullptr;  // the grading's live cost per joint; null: not known
};

class Coach {
 public:
  // The routine's steps (praise at each step's end), length, the author's words and the
  // expert's motion (null: no pace or stillness cues). They must outlive the session.
  void setRoutine(std::span<const RoutineStep> steps, std::size_t frames,
                  std::span<const AuthoredCue> authored,
                  const RoutineMotion* motion = nullptr) noexcept;
  void reset(std::int64_t nowUs) noexcept;
  // The floor the session is measured above (scoreFloor() of its source; zero from skeletons,
  // the default): a limb whose live cost is within it is not told (above).
  void setTrackerFloor(const JointCosts& floor) noexcept { floor_ = floor; }
  // The floor at each expert frame (Routine::trackerLiveFloor, the expert's own live cost through
  // the tracker where the warping path matched it): in place of the session's floor, a limb is
  // compared with it at the frame it is matched to (empty, the default: the session's floor). It
  // must outlive the session.
  void setTrackerLiveFloor(std::span<const JointCosts> perFrame) noexcept { liveFloor_ = perFrame; }
  // Returns true when a new cue was given (current() then holds it).
  bool update(const CoachFrame& f) noexcept;
  // The cue on the screen now (empty: nothing to say).
  const Cue& current() const noexcept { return current_; }
  // The advice of the session: the correction that was the candidate in the most frames (told
  // or not: a mistake late in a short routine may never last a second before its end), counted
  // first by its arm, leg or trunk and then by segment and direction, worded with the expert at
  // its last sight; empty when there was none.
  const Cue& mainAdvice() const noexcept { return advice_; }
  std::size_t correctionsGiven() const noexcept { return correctionsGiven_; }
  std::size_t stepsDone() const noexcept { return stepsDone_; }

 private:
  Cue candidate(const CoachFrame& f) noexcept;
  Cue paceCandidate(const CoachFrame& f) const noexcept;
  std::size_t backFirst(const CoachFrame& f, std::size_t worst,
                        const LimbFlags& withinFloor) const noexcept;
  bool movingWhenStill(const CoachFrame& f, std::size_t limb) const noexcept;
  bool withinTrackerFloor(const CoachFrame& f, std::size_t limb) const noexcept;
  bool isOff(const CoachFrame& f, std::size_t limb) const noexcept;
  void countChains(const CoachFrame& f, const Cue& c) noexcept;
  bool showsError(std::size_t limb) const noexcept;
  std::int64_t pendingShownUs(bool* bothSides) const noexcept;
  // The pending error was a candidate within kFlickerUs: it shows now.
  bool shownNow(std::int64_t nowUs) const noexcept {
    return !pending_.empty() && nowUs - pendingSeenUs_ <= kFlickerUs;
  }
  // A correction not showing for the moment whose arm, leg or trunk the grading still calls off.
  bool heldByItsChain() const noexcept {
    return pending_.priority == CuePriority::Correction && chainOff_[chainTop(pending_.limb)];
  }
  // Some arm, leg or trunk whose error showed is still off: the error is not over, though
  // another may be pending (a marcher's knee not lifted, between its lifts).
  bool anErrorHeld() const noexcept {
    for (std::size_t t = 0; t < kLimbCount; ++t)
      if (chainOff_[t] && chainShownUs_[t] > 0) return true;
    return false;
  }
  bool give(const Cue& c, std::int64_t nowUs) noexcept;
  void checkSteps(const CoachFrame& f) noexcept;
  void givePraiseDue(std::int64_t nowUs) noexcept;
  void countAdvice(const Cue& c, const Skeleton& expert) noexcept;

  std::span<const RoutineStep> steps_;
  std::span<const AuthoredCue> authored_;
  std::size_t frames_ = 0;
  LimbErrors errors_{};
  Cue current_, pending_, advice_;
  std::int64_t pendingSinceUs_ = 0, pendingSeenUs_ = 0;
  std::int64_t pendingOwnSeenUs_ = 0;  // its own segment and kind, not only its chain
  std::int64_t lastNewUs_ = 0, shownUs_ = 0, lastCorrectionUs_ = 0;
  bool anyCue_ = false;
  bool correctedInStep_ = false;
  bool praiseDue_ = false, praiseLast_ = false;  // a step done well, not yet praised
  std::int64_t stepErrorUs_ = 0, lastUpdateUs_ = 0, startUs_ = 0;  // how long an error lasted in this step
  std::int64_t stepOffUs_ = 0;  // how long some limb was off in this step, told or not
  std::size_t stepsDone_ = 0, nextStep_ = 0, correctionsGiven_ = 0;
  const RoutineMotion* motion_ = nullptr;
  JointCosts floor_{};
  std::span<const JointCosts> liveFloor_;
  std::array<std::size_t, kPaceWindowFrames> matches_{};
  std::size_t matchCount_ = 0;
  // The person's limb directions in the last kMotionWindowFrames (a ring, matchCount_ frames).
  std::array<std::array<Vec3, kMotionWindowFrames>, kLimbCount> userDirections_{};
  // Frames each (limb, kind) was the candidate, for mainAdvice().
  std::array<std::array<std::uint32_t, kCueKindCount>, kLimbCount> adviceFrames_{};
  std::array<std::array<std::uint32_t, kCueKindCount>, kLimbCount> bothFrames_{};
  std::array<std::uint32_t, kLimbCount> chainFrames_{};  // per chainTop(): its corrections' frames
  // Per chainTop(): how long its error has shown while the chain stayed off, and when the chain
  // was last off (a chain back on for kFlickerUs starts over).
  std::array<std::int64_t, kLimbCount> chainShownUs_{};
  std::array<std::int64_t, kLimbCount> chainOffSeenUs_{};
  std::array<bool, kLimbCount> chainOff_{};
  std::size_t lastShownChain_ = kNoLimb;  // the chain the last frame's correction was of
  std::array<std::array<std::int64_t, kCueKindCount>, kLimbCount> chainKindUs_{};  // by kind
};

}  // namespace tandem::coaching
