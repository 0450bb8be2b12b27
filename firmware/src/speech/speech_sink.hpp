#pragma once
// Where the speaker's utterances go: the box's sound device (speech/alsa_output.hpp) or a track
// on the session's timeline (speech/speech_track.hpp). The sink also says when the next
// utterance can begin, on the frame loop's clock: a device now, once the last one has sounded; a
// track where its last utterance ends.
// \context the speech thread only.

#include <atomic>
#include <cstdint>
#include <span>

#include "core/result.hpp"

namespace tandem::speech {

class SpeechSink {
 public:
  virtual ~SpeechSink() = default;
  // When an utterance handed over now would begin (nowUs: the loop's clock now).
  virtual std::int64_t nextStartUs(std::int64_t nowUs) noexcept = 0;
  // Sounds the samples (mono, 16-bit, the engine's rate) from startUs; returns when they have
  // sounded, or at once when cut becomes true (what is left is not played).
  virtual Result<void> play(std::span<const std::int16_t> pcm, std::int64_t startUs,
                            const std::atomic<bool>& cut) = 0;
};

}  // namespace tandem::speech
