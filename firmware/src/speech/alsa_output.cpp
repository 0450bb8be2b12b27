#include "speech/alsa_output.hpp"

#include <alsa/asoundlib.h>

#include <algorithm>
#include <cstdarg>

namespace tandem::speech {

namespace {

// ALSA's own messages (several lines on stderr for a box with no card) would bury the one line
// the kiosk writes: they are left out, and the error codes say what failed.
void quiet(const char*, int, const char*, int, const char*, ...) {}

constexpr unsigned kLatencyUs = 100'000;  // the device's buffer: short enough for a mute to cut

}  // namespace

Result<std::unique_ptr<AlsaOutput>> AlsaOutput::open(const std::string& device, int sampleRate) {
  snd_lib_error_set_handler(quiet);
  snd_pcm_t* pcm = nullptr;
  if (const int e = snd_pcm_open(&pcm, device.c_str(), SND_PCM_STREAM_PLAYBACK, 0); e < 0)
    return fail(ErrorCode::NotFound, "no sound device '" + device + "' (" + snd_strerror(e) + ")");
  if (const int e = snd_pcm_set_params(pcm, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED,
                                       1, static_cast<unsigned>(sampleRate), 1, kLatencyUs);
      e < 0) {
    snd_pcm_close(pcm);
    return fail(ErrorCode::Unsupported, "sound device '" + device +
                                            "' refuses mono 16-bit sound (" + snd_strerror(e) + ")");
  }
  return std::unique_ptr<AlsaOutput>(new AlsaOutput(pcm, device, sampleRate));
}

AlsaOutput::~AlsaOutput() {
  snd_pcm_close(pcm_);
}

Result<void> AlsaOutput::play(std::span<const std::int16_t> pcm, std::int64_t,
                              const std::atomic<bool>& cut) {
  const std::size_t chunk = static_cast<std::size_t>(rate_ / 20);  // 50 ms
  std::size_t at = 0;
  while (at < pcm.size()) {
    if (cut.load(std::memory_order_acquire)) {
      snd_pcm_drop(pcm_);
      snd_pcm_prepare(pcm_);
      return {};
    }
    const std::size_t n = std::min(chunk, pcm.size() - at);
    snd_pcm_sframes_t w = snd_pcm_writei(pcm_, pcm.data() + at, n);
    if (w < 0) w = snd_pcm_recover(pcm_, static_cast<int>(w), 1);  // an underrun, a suspend
    if (w < 0)
      return fail(ErrorCode::Io, "sound device '" + device_ + "': " + snd_strerror(static_cast<int>(w)));
    at += static_cast<std::size_t>(w);
  }
  // Until it has sounded; then ready for the next one.
  snd_pcm_drain(pcm_);
  snd_pcm_prepare(pcm_);
  return {};
}

}  // namespace tandem::speech
