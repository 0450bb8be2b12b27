#include "loop/session_grading_stage.hpp"

namespace tandem::loop {

Result<void> SessionGradingStage::configure(const LoopContext& loop) {
  if (auto g = grader_.configure(loop.routines, loop.settings.dtwWindow); !g) return g;
  worker_ = std::make_unique<GradingWorker>(grader_, &closing_);
  working_.configure(loop.clock);
  return {};
}

void SessionGradingStage::onFrame(FrameContext& frame, LoopContext& loop) noexcept {
  if (!frame.user) return;
  if (loop.kiosk.state() == kiosk::State::Session) {
    // Nobody in view: an empty room (or a frozen, all-Inferred skeleton) is not graded as a
    // statue; after a while the session ends unstored.
    if (frame.nowUs - loop.session.personSeenUs >= loop.settings.absentEndUs) {
      loop.apply(loop.kiosk.onNobodyInView(frame.nowUs), frame.nowUs);
      return;
    }
    if (!frame.inView) {
      ++loop.counters.pausedFrames;
      return;
    }
    StageTimer t(loop.timings, Stage::Grading);
    grader_.push(*frame.user);
    frame.graded = true;
    ++loop.counters.graded;
  }
  // The countdown's frames: the user stands in the start pose, and the session's noise floor is
  // measured on them when it begins (GradingStage::reset).
  if (loop.kiosk.state() == kiosk::State::Countdown) grader_.observeStill(*frame.user);
}

void SessionGradingStage::onActions(kiosk::Actions a, std::int64_t, LoopContext& loop) noexcept {
  using kiosk::Action;
  if (a.has(Action::NextRoutine)) {
    selectWanted_ = true;  // the grader's hold search, off the loop
    handOver(loop);
  }
  if (a.has(Action::BeginSession)) grader_.reset();
  if (a.has(Action::EndSession)) {
    // Closed off the loop (a replay of it, GradingStage::finish); the kiosk shows "scoring"
    // until onReady() has the result.
    loop.session.outcome.frames = grader_.pushed();
    loop.session.outcome.valid = loop.session.outcome.frames > 0;
    closing_.closing();
    finishWanted_ = true;
    handOver(loop);
  }
}

void SessionGradingStage::onReady(std::int64_t nowUs, LoopContext& loop) noexcept {
  if (worker_->takeDone() == GradingWorker::Job::Finish) {
    closing_.closed(loop.session.outcome);
    sessions_.scored(grader_, loop);
    loop.apply(loop.kiosk.onSessionScored(nowUs), nowUs);
  }
  handOver(loop);
}

// One job at a time: a session's close first (its result is awaited), then a routine picked.
void SessionGradingStage::handOver(LoopContext& loop) noexcept {
  if (finishWanted_ && worker_->finish()) finishWanted_ = false;
  if (selectWanted_ && worker_->select(loop.session.selected)) selectWanted_ = false;
  working_.whileBusy(worker_->busy());
  loop.kiosk.setGraderReady(!worker_->busy() && !finishWanted_ && !selectWanted_);
}

}  // namespace tandem::loop
