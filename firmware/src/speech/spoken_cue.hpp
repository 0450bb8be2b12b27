#pragma once
// A cue to be spoken (SPEC §7.2: the same words the screen shows), as the frame loop hands it to
// the speech thread: fixed-size, copied by value, no allocation.
//
// Priorities: a notice (the session paused) outranks a correction, which outranks praise. A cue
// that waited too long for the speaker is dropped rather than said late: a correction speaks of
// the limb's error at the moment it was shown, and the routines' movements go from one phase to
// the next within two seconds (a curl's lift, a march's step), so after that it would name an
// error of a phase already over; praise and notices stay true for longer.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace tandem::speech {

enum class CuePriority : std::uint8_t { Praise, Correction, Notice };

inline constexpr std::size_t kMaxCueChars = 119;

// The longest a cue may wait between being shown and beginning to sound.
constexpr std::int64_t maxWaitUs(CuePriority p) noexcept {
  switch (p) {
    case CuePriority::Correction:
      return 2'000'000;
    case CuePriority::Praise:
      return 4'000'000;
    case CuePriority::Notice:
      return 5'000'000;
  }
  return 0;
}

struct SpokenCue {
  std::array<char, kMaxCueChars + 1> text{};  // NUL-terminated
  std::uint8_t length = 0;
  CuePriority priority = CuePriority::Correction;
  std::int64_t atUs = 0;  // on the frame loop's clock, when the screen showed it
  std::uint32_t id = 0;   // 0, 1, 2... in the order the loop said them

  std::string_view words() const noexcept { return {text.data(), length}; }
  // Words longer than kMaxCueChars are cut at the last space that fits.
  static SpokenCue make(std::string_view words, CuePriority p, std::int64_t atUs) noexcept {
    SpokenCue c;
    if (words.size() > kMaxCueChars) {
      words = words.substr(0, kMaxCueChars);
      if (const auto space = words.rfind(' '); space != std::string_view::npos && space > 0)
        words = words.substr(0, space);
    }
    std::copy(words.begin(), words.end(), c.text.begin());
    c.length = static_cast<std::uint8_t>(words.size());
    c.priority = p;
    c.atUs = atUs;
    return c;
  }
};

// What the frame loop sees of the speech thread (speech/speaker.hpp): queue a cue, or silence
// what is queued and sounding (a long press of start mutes the session).
// \context from the loop thread; neither blocks nor allocates.
class SpeechPort {
 public:
  virtual ~SpeechPort() = default;
  // False when the queue is full (the cue is dropped and counted).
  virtual bool say(std::string_view words, CuePriority priority, std::int64_t atUs) noexcept = 0;
  virtual void hush() noexcept = 0;
};

}  // namespace tandem::speech
