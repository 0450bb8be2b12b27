#pragma once
// The session's spoken track (`tandem demo --audio-out FILE.wav`): each utterance placed at the
// moment it would begin on the box, on the session's timeline (time zero: the session's start),
// silence between; an utterance begins at its cue's time or, when the last one is still
// sounding, where that one ends. So the track is what a person at the box would have heard.
// \context setOrigin() from any thread before the first cue; the rest from the speech thread,
// finish() once the speaker has finished.

#include <atomic>
#include <cstdint>

#include "speech/speech_sink.hpp"
#include "speech/wav_file.hpp"

namespace tandem::speech {

class SpeechTrack final : public SpeechSink {
 public:
  explicit SpeechTrack(WavWriter wav) : wav_(std::move(wav)) {}

  void setOrigin(std::int64_t us) noexcept { originUs_.store(us, std::memory_order_release); }
  std::int64_t originUs() const noexcept { return originUs_.load(std::memory_order_acquire); }
  std::int64_t nextStartUs(std::int64_t nowUs) noexcept override;
  Result<void> play(std::span<const std::int16_t> pcm, std::int64_t startUs,
                    const std::atomic<bool>& cut) override;
  // Silence up to endUs (the session's end; an utterance running past it is kept whole), and the
  // file is closed.
  Result<void> finish(std::int64_t endUs);
  double seconds() const noexcept;

 private:
  std::uint64_t sampleAt(std::int64_t us) const noexcept;
  WavWriter wav_;
  std::atomic<std::int64_t> originUs_{0};
};

}  // namespace tandem::speech
