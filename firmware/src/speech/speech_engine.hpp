#pragma once
// Words to sound, offline: espeak-ng's library (Debian's libespeak-ng1 and its voice data),
// synthesising synchronously into memory; what the PCM then goes to (ALSA, a WAV track) is the
// caller's. Mono 16-bit samples at sampleRate() (22050 Hz for espeak-ng's voices).
// espeak-ng keeps one global state per process: it is set up once, on the first open(), and every
// synthesis is serialised; in the kiosk only the speech thread synthesises.
// \context open() and synthesize() from any thread (synthesize() allocates: never on the loop).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"

namespace tandem::speech {

struct VoiceOptions {
  std::string voice = "en";
  // Slower than espeak-ng's 175 for a person three metres away, often older, mid-movement:
  // chosen, not measured.
  int wordsPerMinute = 150;
  std::string dataPath;  // "" : espeak-ng's installed data (or $ESPEAK_DATA_PATH)
};

class SpeechEngine {
 public:
  static Result<SpeechEngine> open(const VoiceOptions& options);

  int sampleRate() const noexcept { return sampleRate_; }
  // Appends the words' samples to out.
  Result<void> synthesize(std::string_view words, std::vector<std::int16_t>& out) const;

 private:
  SpeechEngine(int rate, VoiceOptions o) : sampleRate_(rate), options_(std::move(o)) {}
  int sampleRate_ = 0;
  VoiceOptions options_;
};

}  // namespace tandem::speech
