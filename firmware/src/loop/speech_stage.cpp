#include "loop/speech_stage.hpp"

#include <algorithm>
#include <cstring>

namespace tandem::loop {

std::string_view sessionCueWords(const display::SessionScreen& s, std::span<char> room) noexcept {
  if (s.worstLimb.empty() || room.empty()) return {};
  // As display/screens.cpp draws it.
  constexpr std::string_view kLead = "Watch your ";
  const std::size_t lead = std::min(kLead.size(), room.size());
  std::memcpy(room.data(), kLead.data(), lead);
  const std::size_t limb = std::min(s.worstLimb.size(), room.size() - lead);
  std::memcpy(room.data() + lead, s.worstLimb.data(), limb);
  return {room.data(), lead + limb};
}

void SpeechStage::onSessionFrame(const display::SessionScreen& s, bool muted,
                                 std::int64_t nowUs) noexcept {
  if (!port_) return;
  if (muted) {
    if (!muted_) port_->hush();
    muted_ = true;
    return;
  }
  muted_ = false;
  const std::string_view words = sessionCueWords(s, room_);
  if (words.empty()) return;
  const bool same = words == std::string_view(last_.data(), lastLength_);
  if (same && nowUs - lastUs_ < kRepeatUs) return;
  port_->say(words, speech::CuePriority::Correction, nowUs);
  ++said_;
  lastLength_ = std::min(words.size(), last_.size());
  std::memcpy(last_.data(), words.data(), lastLength_);
  lastUs_ = nowUs;
}

}  // namespace tandem::loop
