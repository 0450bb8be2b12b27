#pragma once
// What a stick's `tandem export` did (store/export_watch.hpp), for the kiosk's screen: taken from
// the watcher (it reads the status file off the loop) and handed to the kiosk, which shows it once
// nobody trains (idle, the result, or over another message).
// \context the loop thread.

#include <cstdint>

#include "loop/stage.hpp"
#include "store/export_watch.hpp"

namespace tandem::loop {

class ExportNoticeStage final : public PipelineStage {
 public:
  void onFrame(FrameContext& frame, LoopContext& loop) noexcept override {
    (void)frame, (void)loop;
  }
  void afterStep(std::int64_t nowUs, LoopContext& loop) noexcept override;
  const store::ExportNotice& notice() const noexcept { return notice_; }

 private:
  store::ExportNotice notice_;  // the last export's, copied on the loop
  bool pending_ = false;        // not yet shown (a session was running)
};

}  // namespace tandem::loop
