#include "loop/speech_stage.hpp"

#include <algorithm>
#include <cstring>

namespace tandem::loop {

std::string_view sessionCueWords(const display::SessionScreen& s, std::span<char> room) noexcept {
  if (s.cue.empty() || room.empty()) return {};
  const std::size_t n = std::min(s.cue.size(), room.size());
  std::memcpy(room.data(), s.cue.data(), n);
  return {room.data(), n};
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
  port_->say(words, s.praise ? speech::CuePriority::Praise : speech::CuePriority::Correction,
             nowUs);
  ++said_;
  lastLength_ = std::min(words.size(), last_.size());
  std::memcpy(last_.data(), words.data(), lastLength_);
  lastUs_ = nowUs;
}

}  // namespace tandem::loop
