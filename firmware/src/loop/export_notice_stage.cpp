#include "loop/export_notice_stage.hpp"

namespace tandem::loop {

void ExportNoticeStage::afterStep(std::int64_t nowUs, LoopContext& loop) noexcept {
  if (loop.ports.exports && loop.ports.exports->latest(notice_, notice_.version)) pending_ = true;
  if (!pending_) return;
  loop.apply(loop.kiosk.onStickExport(nowUs), nowUs);
  pending_ = !(loop.kiosk.state() == kiosk::State::Message &&
               loop.kiosk.messageTopic() == kiosk::MessageTopic::StickExport);
}

}  // namespace tandem::loop
