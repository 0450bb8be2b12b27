#include "loop/recording_stage.hpp"

#include <cstdio>

namespace tandem::loop {

Result<void> RecordingStage::configure(LoopContext& loop) {
  if (loop.settings.recordFolder.empty()) return {};
  if (auto r = recorder_.configure(loop.settings.recordMaxFrames); !r) return r;
  saver_ = std::make_unique<RecordingSaver>(loop.settings.recordFolder);
  loop.kiosk.setRecordingAvailable(true);
  return {};
}

void RecordingStage::onFrame(FrameContext& frame, LoopContext& loop) noexcept {
  if (!frame.voted || !recorder_.recording()) return;
  // The take in the main sensor's frame, timed by the loop's clock (the main sensor may be the
  // one missing, and the marks and the stop are the loop's times).
  Skeleton taken = *frame.voted;
  taken.timestampUs = frame.nowUs;
  recorder_.push(taken);
  if (recorder_.overflowed()) loop.apply(loop.kiosk.onRecordingFull(frame.nowUs), frame.nowUs);
}

void RecordingStage::onActions(kiosk::Actions a, std::int64_t nowUs, LoopContext& loop) noexcept {
  using kiosk::Action;
  if (a.has(Action::BeginRecording)) recorder_.start(nowUs);
  if (a.has(Action::MarkStep)) recorder_.markStep(nowUs);
  if (a.has(Action::CancelRecording)) recorder_.stop(nowUs);
  if (a.has(Action::GiveUpSaving)) {
    take_ = SavedTake{};
    std::snprintf(take_.where.data(), take_.where.size(),
                  "the card did not finish writing within %lld s (the take may still appear)",
                  static_cast<long long>(loop.settings.timings.savingTimeoutUs / 1'000'000));
    loop.log(service::LogLevel::Warning, "take not saved in time");
  }
  if (a.has(Action::EndRecording) && saver_) {
    recorder_.stop(nowUs);
    saver_->save(recorder_);  // the recorder is left alone until the saver's answer
  }
}

void RecordingStage::onReady(std::int64_t nowUs, LoopContext& loop) noexcept {
  const SavedTake* t = nullptr;
  if (!saver_ || !saver_->takeResult(t)) return;
  take_ = *t;  // the saver's thread told the journal (a path outgrows a log record's text)
  loop.apply(loop.kiosk.onRecordingSaved(take_.ok, nowUs), nowUs);
  loop.dirty = true;  // the screen says where it went
}

void RecordingStage::afterStep(std::int64_t, LoopContext& loop) noexcept {
  // A take still being written (past its timeout) holds the recorder: no new take meanwhile.
  if (saver_) loop.kiosk.setRecordingAvailable(!saver_->busy());
}

}  // namespace tandem::loop
