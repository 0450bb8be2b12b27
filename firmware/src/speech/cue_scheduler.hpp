#pragma once
// Which waiting cue the speaker says next (SPEC §7.2: one cue at a time). Among the cues shown by
// the moment the next utterance can begin: those that waited longer than their priority allows
// are dropped (stale), the highest priority wins, and of that priority the newest, since it is
// what the screen shows now; the older ones of that priority are dropped (superseded). Lower
// priorities wait their turn within their own age limit.
// \context the speech thread only.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "speech/spoken_cue.hpp"

namespace tandem::speech {

enum class CueFate : std::uint8_t { Spoken, Stale, Superseded, QueueFull, Hushed, Unsaid };
const char* cueFateName(CueFate f) noexcept;

struct DroppedCue {
  SpokenCue cue;
  CueFate fate = CueFate::Stale;
};

class CueScheduler {
 public:
  static constexpr std::size_t kCapacity = 32;

  // False when full: the cue is not kept (the caller records it as dropped).
  bool add(const SpokenCue& c) noexcept;
  bool empty() const noexcept { return count_ == 0; }
  std::size_t size() const noexcept { return count_; }
  // The earliest time at which a waiting cue was shown (empty(): none).
  std::int64_t earliestUs() const noexcept;
  // The cue to say when an utterance begins at startUs, among those shown by then; the cues it
  // dropped are in dropped() until the next call. False when none is left to say.
  bool pick(std::int64_t startUs, SpokenCue& out) noexcept;
  std::span<const DroppedCue> dropped() const noexcept { return {dropped_.data(), droppedCount_}; }
  // Empties the queue; the cues are in dropped() with this fate.
  void clear(CueFate why) noexcept;

 private:
  void drop(std::size_t i, CueFate why) noexcept;

  std::array<SpokenCue, kCapacity> pending_{};
  std::size_t count_ = 0;
  std::array<DroppedCue, kCapacity> dropped_{};
  std::size_t droppedCount_ = 0;
};

}  // namespace tandem::speech
