#include "speech/speech_engine.hpp"

#include <espeak-ng/speak_lib.h>

#include <mutex>

namespace tandem::speech {

namespace {

std::mutex& engineMutex() {
  static std::mutex m;
  return m;
}

// Set up once (espeak-ng keeps it for the process): the sample rate, or the error.
struct Setup {
  int sampleRate = -1;
  std::string dataPath;
};
Setup& setup() {
  static Setup s;
  return s;
}

// espeak-ng's synchronous callback: the samples of each chunk, to the buffer of the call.
int collect(short* wav, int samples, espeak_EVENT* events) {
  if (wav == nullptr || samples <= 0 || events == nullptr) return 0;
  auto* out = static_cast<std::vector<std::int16_t>*>(events->user_data);
  if (out) out->insert(out->end(), wav, wav + samples);
  return 0;
}

}  // namespace

Result<SpeechEngine> SpeechEngine::open(const VoiceOptions& options) {
  std::lock_guard lock(engineMutex());
  Setup& s = setup();
  if (s.sampleRate <= 0) {
    // DONT_EXIT: without it espeak-ng ends the process when its data is missing.
    const int rate =
        espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0,
                          options.dataPath.empty() ? nullptr : options.dataPath.c_str(),
                          espeakINITIALIZE_DONT_EXIT);
    if (rate <= 0) {
      return fail(ErrorCode::NotFound,
                  "espeak-ng could not load its voice data" +
                      (options.dataPath.empty() ? std::string() : " from " + options.dataPath));
    }
    espeak_SetSynthCallback(collect);
    s.sampleRate = rate;
    s.dataPath = options.dataPath;
  }
  if (espeak_SetVoiceByName(options.voice.c_str()) != EE_OK)
    return fail(ErrorCode::NotFound, "espeak-ng has no voice '" + options.voice + "'");
  if (options.wordsPerMinute < espeakRATE_MINIMUM || options.wordsPerMinute > espeakRATE_MAXIMUM)
    return fail(ErrorCode::InvalidArgument, "speech rate must lie from 80 to 450 words a minute");
  return SpeechEngine(s.sampleRate, options);
}

Result<void> SpeechEngine::synthesize(std::string_view words, std::vector<std::int16_t>& out) const {
  const std::string text(words);  // espeak-ng reads a NUL-terminated string
  std::lock_guard lock(engineMutex());
  // Each engine's own voice and rate, since the library's are global.
  if (espeak_SetVoiceByName(options_.voice.c_str()) != EE_OK ||
      espeak_SetParameter(espeakRATE, options_.wordsPerMinute, 0) != EE_OK)
    return fail(ErrorCode::Io, "espeak-ng refused its voice settings");
  const espeak_ERROR e = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0,
                                      espeakCHARS_UTF8, nullptr, &out);
  if (e != EE_OK) return fail(ErrorCode::Io, "espeak-ng could not say \"" + text + "\"");
  return {};
}

}  // namespace tandem::speech
