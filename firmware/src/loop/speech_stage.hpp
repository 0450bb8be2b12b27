#pragma once
// The loop's spoken cues (SPEC §7.2: the same words the screen shows, spoken where a sound device
// exists): per drawn frame of a session, the session screen's cue is read through
// sessionCueWords() and handed to the speech thread (speech/speaker.hpp) when it is new: when
// the words change, or when the same words are still shown kRepeatUs after they were last said.
// A long press of start mutes the rest of the session: what waits or sounds is silenced.
// Budget (SPEC §11): a comparison (tens of nanoseconds) and, for a new cue, a copy into a fixed
// ring and a futex wake (a few microseconds); tests/bench/speech_bench.cpp.
// \context configure() at start; the rest from the loop thread (no allocation, no wait).

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "display/screens.hpp"
#include "loop/stage.hpp"
#include "speech/spoken_cue.hpp"

namespace tandem::loop {

// The words of the session screen's cue as the screen shows them ("Keep your upper arms at your
// sides"), written into room; empty when the screen shows no cue.
std::string_view sessionCueWords(const display::SessionScreen& s, std::span<char> room) noexcept;

class SpeechStage final : public PipelineStage {
 public:
  // A cue still shown is said again after this long: a reminder, not a stream of words.
  static constexpr std::int64_t kRepeatUs = 8'000'000;

  void configure(speech::SpeechPort* port) noexcept { port_ = port; }
  void onFrame(FrameContext& frame, LoopContext& loop) noexcept override {
    (void)frame, (void)loop;
  }
  // A session that ended (or was abandoned) forgets its last cue.
  void onActions(kiosk::Actions actions, std::int64_t nowUs, LoopContext& loop) noexcept override {
    (void)nowUs, (void)loop;
    if (actions.has(kiosk::Action::EndSession) || actions.has(kiosk::Action::AbandonSession))
      onSessionEnd();
  }
  bool speaking() const noexcept { return port_ != nullptr; }
  void onSessionFrame(const display::SessionScreen& s, bool muted, std::int64_t nowUs) noexcept;
  // The session is over: its last cue is forgotten (the next session's first one is said).
  void onSessionEnd() noexcept { lastLength_ = 0; }
  std::uint64_t cuesSaid() const noexcept { return said_; }

 private:
  speech::SpeechPort* port_ = nullptr;
  std::array<char, speech::kMaxCueChars + 1> room_{};
  std::array<char, speech::kMaxCueChars + 1> last_{};
  std::size_t lastLength_ = 0;
  std::int64_t lastUs_ = 0;
  bool muted_ = false;
  std::uint64_t said_ = 0;
};

}  // namespace tandem::loop
