#pragma once
// Grading in the session (SPEC §1 step 6, §7.1): the countdown's frames measure the user's noise
// floor, each session frame with somebody in view is pushed to the grader (nobody in view: the
// frame waits, and after absentEndUs the session ends unstored), and the session is closed and a
// routine selected off the loop by the grading worker, one job at a time, the close first.
// \context configure() at create (allocates); the rest from the loop (no allocation). While the
// worker is busy the grader is its own: the loop reads it only after the worker is done.

#include <memory>

#include "loop/grading_stage.hpp"
#include "loop/grading_worker.hpp"
#include "loop/session_keeper.hpp"
#include "loop/stage.hpp"
#include "loop/time_hold.hpp"

namespace tandem::loop {

class SessionGradingStage final : public PipelineStage {
 public:
  // closing: the session's other closing work, done by the worker with the grader's (its
  // closed() then fills the outcome on the loop, before the keeper stores it).
  SessionGradingStage(SessionKeeper& sessions, SessionCloser& closing)
      : sessions_(sessions), closing_(closing) {}
  Result<void> configure(const LoopContext& loop);

  void onFrame(FrameContext& frame, LoopContext& loop) noexcept override;
  void onActions(kiosk::Actions actions, std::int64_t nowUs, LoopContext& loop) noexcept override;
  int fd() const noexcept override { return worker_->busy() ? worker_->fd() : -1; }
  void onReady(std::int64_t nowUs, LoopContext& loop) noexcept override;

  const GradingStage& grader() const noexcept { return grader_; }

 private:
  void handOver(LoopContext& loop) noexcept;

  SessionKeeper& sessions_;
  SessionCloser& closing_;
  GradingStage grader_;
  std::unique_ptr<GradingWorker> worker_;             // grader_ is the worker's while busy()
  bool finishWanted_ = false, selectWanted_ = false;  // to hand over once the worker is free
  TimeHold working_;  // the loop's time stands while the worker has a job (loop/time_hold.hpp)
};

}  // namespace tandem::loop
