#pragma once
// Recording (technician mode, SPEC §9): while a take runs, each voted skeleton (in the main
// sensor's frame, timed by the loop's clock) goes into the recorder's fixed storage, the steps
// marked by the buttons; a finished take is written off the loop by the saver, whose answer says
// where it went or why not.
// \context configure() at create (allocates the take's storage when the mode is on); the rest
// from the loop (no allocation).

#include <memory>

#include "loop/recording_saver.hpp"
#include "loop/stage.hpp"
#include "record/routine_recorder.hpp"

namespace tandem::loop {

class RecordingStage final : public PipelineStage {
 public:
  // No technician mode without settings.recordFolder.
  Result<void> configure(LoopContext& loop);

  void onFrame(FrameContext& frame, LoopContext& loop) noexcept override;
  void onActions(kiosk::Actions actions, std::int64_t nowUs, LoopContext& loop) noexcept override;
  int fd() const noexcept override { return saver_ ? saver_->fd() : -1; }
  void onReady(std::int64_t nowUs, LoopContext& loop) noexcept override;
  void afterStep(std::int64_t nowUs, LoopContext& loop) noexcept override;

  std::size_t framesRecorded() const noexcept { return recorder_.frames(); }
  // The last take, once saved or refused (ok, where, or why not).
  const SavedTake& lastTake() const noexcept { return take_; }

 private:
  record::RoutineRecorder recorder_;       // the take, in fixed storage
  std::unique_ptr<RecordingSaver> saver_;  // null: no technician mode
  SavedTake take_;
};

}  // namespace tandem::loop
