#pragma once
// A coaching cue (SPEC §7.2): one short imperative in plain words, what it is about (the limb and
// the direction of its error), how much it matters, and when it was given. Fixed-size, so that
// the frame loop makes and copies cues without allocating; the screen shows text() and the
// speech engine says the same words.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/joints.hpp"

namespace tandem::coaching {

// What was wrong, in the body frame (core/body_frame.hpp), or what the cue is instead.
enum class CueKind : std::uint8_t {
  None,
  Low,       // the limb's far end below the expert's
  High,      // above it
  Forward,   // in front of it
  Back,      // behind it
  Wide,      // further out to the person's side
  Narrow,    // further in, towards the body's middle
  Bent,      // the joint at the limb's far end (elbow, knee) bent more than the expert's
  Straight,  // bent less
  Moving,    // moving while the expert keeps it still
  TooFast,   // ahead of the expert's pace (the warping path's slope)
  TooSlow,   // behind it
  Praise,    // a step done well
};
inline constexpr std::size_t kCueKindCount = 13;

// The names a routine file writes for the kinds an author may give words to (Low..Moving).
std::string_view cueKindName(CueKind k) noexcept;
// The kind of that name among Low..Moving; None when it is none of them.
CueKind cueKindByName(std::string_view name) noexcept;

inline constexpr std::size_t kNoLimb = kLimbCount;

// A sentence in fixed storage; longer text is cut at the room.
class CueText {
 public:
  static constexpr std::size_t kRoom = 95;
  void assign(std::string_view s) noexcept {
    len_ = static_cast<std::uint8_t>(std::min(s.size(), kRoom));
    std::copy_n(s.data(), len_, chars_.data());
  }
  std::string_view view() const noexcept { return {chars_.data(), len_}; }
  bool empty() const noexcept { return len_ == 0; }
  bool operator==(const CueText& o) const noexcept { return view() == o.view(); }

 private:
  std::array<char, kRoom> chars_{};
  std::uint8_t len_ = 0;
};

// Priorities: a correction of the body before the pace, the pace before praise.
enum class CuePriority : std::uint8_t { Praise = 0, Pace = 1, Correction = 2 };

struct Cue {
  CueKind kind = CueKind::None;
  std::size_t limb = kNoLimb;  // the limb named (kNoLimb: the pace, praise)
  bool bothSides = false;      // the same error on the left and the right: named in the plural
  CuePriority priority = CuePriority::Praise;
  std::int64_t timeUs = 0;  // when it was given (the loop's clock)
  CueText words;

  std::string_view text() const noexcept { return words.view(); }
  bool empty() const noexcept { return kind == CueKind::None; }
  // The same advice (equal words need not be: an author's text may replace ours).
  bool sameAs(const Cue& o) const noexcept {
    return kind == o.kind && limb == o.limb && bothSides == o.bothSides;
  }
};

}  // namespace tandem::coaching
