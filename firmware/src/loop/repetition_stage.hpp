#pragma once
// Repetitions counted live (SPEC §8, §7.2; core/repetitions.hpp): each graded frame of the user,
// in the body frame, counted against the routine's expert, for the session screen's "3 of 10",
// which once a second also catches up with the person's own repetitions made sure by the tally
// off the loop (repetition_tally.hpp; the count shown never goes down, and the session's final
// count is never below it);
// at the session's end the count and the mean range of motion per worked angle against the
// expert's go into the session's outcome, which the result screen shows and the database keeps.
// A routine whose expert does not repeat a movement counts nothing (the screens say nothing).
// Budget: the counter's push per graded frame, a few microseconds. The session's end (the search
// of the person's own motion, tens of milliseconds for a 3-minute session) is done by the grading
// worker with the grader's close (SessionCloser): never on the loop.
// \context configure() at create (allocates: each routine's repetitions found in its recording,
// one counter per routine with its room); the rest from the loop (no allocation).

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "core/repetitions.hpp"
#include "core/routine.hpp"
#include "loop/grading_worker.hpp"
#include "loop/repetition_tally.hpp"
#include "loop/stage.hpp"

namespace tandem::loop {

class RepetitionStage final : public PipelineStage, public SessionCloser {
 public:
  // Ranges kept per session (more repetitions are counted, their ranges still in the mean).
  static constexpr std::size_t kRangesKept = 64;

  void configure(std::span<const Routine> routines);

  void onFrame(FrameContext& frame, LoopContext& loop) noexcept override;
  void onActions(kiosk::Actions actions, std::int64_t nowUs, LoopContext& loop) noexcept override;

  // The routine picked repeats a movement: its count is meaningful.
  bool counting() const noexcept { return model() != nullptr; }
  // While the worker closes the session the counter is its own: the count at the end is shown.
  std::size_t counted() const noexcept {
    if (closing_) return countAtEnd_;
    return counters_.empty() ? 0 : counter().count();
  }

  // At a session's end, on the loop, before the grading worker takes the close.
  void closing() noexcept override;
  // On the grading worker's thread, between closing() and closed(): the count finished.
  void closeOffLoop() noexcept override;
  // On the loop, once the worker is done: the session's count and ranges, for the result and
  // the database.
  void closed(SessionOutcome& outcome) noexcept override;
  std::size_t target() const noexcept { return counting() ? model()->repetitions() : 0; }

 private:
  const RepetitionModel* model() const noexcept {
    return selected_ < models_.size() && models_[selected_] ? &*models_[selected_] : nullptr;
  }
  const RepetitionCounter& counter() const noexcept { return counters_[selected_]; }

  std::vector<std::optional<RepetitionModel>> models_;  // per routine; none: no repetitions
  std::vector<RepetitionCounter> counters_;             // per routine, each on its model
  RepetitionTally tally_;                               // the session's own motion, off the loop
  std::size_t selected_ = 0;
  bool inSession_ = false;
  // From a session's end until closed(): the counter closing_ is the worker's (closingRoutine_
  // taken at the end, so that a routine picked meanwhile cannot change which one is finished).
  bool closing_ = false;
  std::size_t closingRoutine_ = 0, countAtEnd_ = 0;
};

}  // namespace tandem::loop
