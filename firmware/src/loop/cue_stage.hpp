#pragma once
// Coaching in words (SPEC §7.2), after grading: the cue of the moment from the user's limbs
// against the routine's frame at the warping path's match (core/coaching/coach.hpp), the log of
// the cues given, and at the session's end the score, its word and the one thing to work on.
// Budget: the limb errors and a sentence per graded frame, a few microseconds.
// The score is measured above the floor of the session's source: a session through the box's body
// tracker (a depth-level sensor) above what the tracker adds to the expert, one from skeletons
// above none (core/coaching/session_score.hpp).
// \context configure() at start (allocates: each routine's still cost, a graded session);
// select(), begin(), push(), finish() and the accessors from the loop (no allocation).

#include <array>
#include <span>
#include <vector>

#include "core/coaching/coach.hpp"
#include "core/coaching/routine_motion.hpp"
#include "core/coaching/session_score.hpp"
#include "core/routine.hpp"
#include "loop/grading_stage.hpp"
#include "loop/session_grading_stage.hpp"
#include "loop/stage.hpp"

namespace tandem::loop {

class CueStage final : public PipelineStage, public SessionScorer {
 public:
  // The cues a session keeps for its summary; more are counted, not kept.
  static constexpr std::size_t kLogCapacity = 64;

  explicit CueStage(const SessionGradingStage& grading) : grading_(grading) {}
  Result<void> configure(std::span<const Routine> routines);

  // As a stage of the loop, after grading: each graded frame, the routine picked, the session's
  // start; and as the sessions' scorer, its score once the grading worker closed it (before it
  // is stored and the result is drawn).
  void onFrame(FrameContext& frame, LoopContext& loop) noexcept override;
  void onActions(kiosk::Actions actions, std::int64_t nowUs, LoopContext& loop) noexcept override;
  int scoreClosedSession(const GradingStage& grading, LoopContext& loop) noexcept override;

  void select(std::size_t routine) noexcept;
  void begin(std::int64_t nowUs) noexcept;
  // One graded frame (after GradingStage::push).
  void push(const Skeleton& userInBodyFrame, const GradingStage& grading,
            std::int64_t nowUs) noexcept;
  // The session's closed cost's terms per joint and worst limb (GradingStage::finish): the score
  // (above the floor of the session's source, session_score.hpp) and the advice.
  void finish(const JointCosts& rankingCosts, std::size_t worstLimb,
              coaching::SessionSource source) noexcept;

  const coaching::Cue& current() const noexcept { return coach_.current(); }
  std::span<const coaching::Cue> given() const noexcept { return {log_.data(), logged_}; }
  std::size_t notLogged() const noexcept { return overflow_; }
  std::int64_t sessionStartUs() const noexcept { return startUs_; }
  int score() const noexcept { return score_; }
  // What the score was mapped from: the session cost's terms per joint, and their sum above the
  // floor (finish()).
  const JointCosts& rankingCosts() const noexcept { return rankingCosts_; }
  float costAboveFloor() const noexcept { return costAboveFloor_; }
  std::string_view scoreWord() const noexcept { return coaching::scoreWord(score_); }
  // The one thing to work on, for a session that was told a correction or was not excellent:
  // the error that was off most often; without one, the limb the closed grading found worst.
  // Empty for an excellent session without corrections.
  const coaching::Cue& advice() const noexcept {
    static const coaching::Cue kNothing{};
    if (coach_.correctionsGiven() == 0 && score_ >= coaching::kExcellentFrom) return kNothing;
    return coach_.mainAdvice().empty() ? fallback_ : coach_.mainAdvice();
  }
  std::size_t stepsDone() const noexcept { return coach_.stepsDone(); }
  // The live score of the step the warping path is in (SPEC §7.2's mapping of the mean live cost
  // over the step's frames so far, per joint above the floor of the session's source as the
  // session's score is; the whole routine where it has no steps): -1 until a second of the step
  // is graded; between steps, the last step's.
  int stepScore() const noexcept { return stepScore_; }
  // The moment of the advice's error: the person and the expert's matched frame (body frame) at
  // the frame its limb scored worst live while it was the main advice; null when the advice is
  // not the coach's main advice (an excellent session, or the closed grading's fallback).
  struct ErrorMoment {
    Skeleton user, expert;
  };
  const ErrorMoment* errorMoment() const noexcept {
    const coaching::Cue& a = advice();
    const bool same = !a.empty() && a.kind == momentOf_.kind && a.limb == momentOf_.limb;
    return same && a.limb < kLimbCount ? &moment_ : nullptr;
  }
  std::size_t steps() const noexcept;
  // The session's live cost per joint at each frame of the routine's first take, where the
  // warping path matched it (the largest over the frames matched to it; NaN where none was):
  // what `tandem routines make` measures the tracker's live floor from (demo/tracker_floor.hpp).
  std::span<const JointCosts> liveCostsByExpertFrame() const noexcept {
    return {liveByFrame_.data(), routines_[selected_].frames.size()};
  }
  float stillCost() const noexcept { return stillCost_[selected_]; }
  // The floor the selected routine's sessions from `source` are scored above.
  const JointCosts& scoreFloor(coaching::SessionSource source) const noexcept {
    return source == coaching::SessionSource::Tracker ? trackerFloor_[selected_]
                                                      : skeletonFloor_[selected_];
  }

 private:
  const SessionGradingStage& grading_;
  std::span<const Routine> routines_;
  std::vector<float> stillCost_;                              // per routine
  std::vector<JointCosts> skeletonFloor_, trackerFloor_;      // per routine (scoreFloor())
  std::vector<std::vector<coaching::AuthoredCue>> authored_;  // per routine
  std::vector<coaching::RoutineMotion> motion_;               // per routine
  std::vector<JointCosts> liveByFrame_;  // the longest routine's frames (liveCostsByExpertFrame())
  std::size_t selected_ = 0;
  coaching::Coach coach_;
  LimbScores live_{};
  std::array<coaching::Cue, kLogCapacity> log_{};
  std::size_t logged_ = 0, overflow_ = 0;
  std::int64_t startUs_ = 0;
  int score_ = 0;
  JointCosts rankingCosts_{};
  float costAboveFloor_ = 0;
  coaching::Cue fallback_;
  coaching::SessionSource source_ = coaching::SessionSource::Skeletons;  // of this session
  std::size_t step_ = 0, stepFrames_ = 0;          // the step scored and its frames so far
  std::array<double, kJointCount> stepCostSum_{};  // its live joint costs summed
  int stepScore_ = -1;
  ErrorMoment moment_;
  coaching::Cue momentOf_;  // the advice moment_ shows
  float momentScore_ = 1;   // its limb's live score then

  void keepErrorMoment(const Skeleton& user, const Skeleton& expert) noexcept;

  void scoreStep(const Routine& r, std::size_t match, const GradingStage& grading) noexcept;
};

}  // namespace tandem::loop
