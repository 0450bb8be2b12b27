#pragma once
// The sessions and who trains (SPEC §8, §10): the routine picked, the profile picked (the
// roster, kept current off the loop), each session's times and outcome, this run's costs per
// session, and the hand-over of every finished session to the database writer, whose trend the
// result screen shows once committed.
// \context configure() at create (allocates); the rest from the loop (no allocation).

#include <string>
#include <vector>

#include "loop/grading_stage.hpp"
#include "loop/stage.hpp"
#include "store/roster_watch.hpp"
#include "store/session_writer.hpp"

namespace tandem::loop {

// Scores a closed session 0-100 before it is stored, so that the database keeps the score the
// person was shown (the coaching's: CueStage, measured above its source's floor).
class SessionScorer {
 public:
  virtual int scoreClosedSession(const GradingStage& grading, LoopContext& loop) noexcept = 0;

 protected:
  ~SessionScorer() = default;
};

class SessionKeeper {
 public:
  // Who scores each closed session (none: the record's score is left unknown).
  void setScorer(SessionScorer* scorer) noexcept { scorer_ = scorer; }
  void configure(LoopContext& loop);
  // A roster changed off the loop: copied in fixed storage, the pick kept by its id.
  void takeRoster(LoopContext& loop) noexcept;
  // Before the stages: the routine or profile picked, a session begun, ended or abandoned.
  void onActions(kiosk::Actions actions, std::int64_t nowUs, LoopContext& loop) noexcept;
  // The session closed by the grader: its outcome and score, this run's history, and the
  // database.
  void scored(const GradingStage& grading, LoopContext& loop) noexcept;

  const store::RosterSnapshot& roster() const noexcept { return roster_; }
  // This routine's session costs since start (the result's chart without a database).
  const std::vector<float>& costHistory() const noexcept { return costHistory_; }
  // The stored trend of the last session, once the writer has committed it; null until then
  // (or without a database).
  const store::ProgressSnapshot* storedTrend(const LoopContext& loop) noexcept;

 private:
  void store(const GradingStage& grading, LoopContext& loop) noexcept;

  SessionScorer* scorer_ = nullptr;
  std::vector<std::string> routineHashes_;  // contentHash() of each routine, made at configure
  std::vector<float> costHistory_;          // capacity fixed at configure
  store::ProgressSnapshot progress_;        // the writer's latest trend, copied on the loop
  store::RosterSnapshot roster_;            // the loop's copy (count 0: no roster)
};

}  // namespace tandem::loop
