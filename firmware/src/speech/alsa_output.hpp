#pragma once
// The box's sound device through ALSA (libasound): mono 16-bit PCM at the engine's rate, resampled
// by ALSA where the device wants another. Each utterance is written in short chunks (a mute cuts
// it within 50 ms) and drained, so that play() returns once it has sounded and the next one
// begins after it.
// \context open() from the control thread; play() from the speech thread.

#include <memory>
#include <string>

#include "speech/speech_sink.hpp"

typedef struct _snd_pcm snd_pcm_t;

namespace tandem::speech {

class AlsaOutput final : public SpeechSink {
 public:
  // device: an ALSA PCM name ("default", "plughw:1,0", "null"). Fails when there is no such
  // device, e.g. a box with no sound card.
  static Result<std::unique_ptr<AlsaOutput>> open(const std::string& device, int sampleRate);
  ~AlsaOutput() override;
  AlsaOutput(const AlsaOutput&) = delete;
  AlsaOutput& operator=(const AlsaOutput&) = delete;

  std::int64_t nextStartUs(std::int64_t nowUs) noexcept override { return nowUs; }
  Result<void> play(std::span<const std::int16_t> pcm, std::int64_t startUs,
                    const std::atomic<bool>& cut) override;

 private:
  AlsaOutput(snd_pcm_t* pcm, std::string device, int rate)
      : pcm_(pcm), device_(std::move(device)), rate_(rate) {}
  snd_pcm_t* pcm_;
  std::string device_;
  int rate_;
};

}  // namespace tandem::speech
