#include "speech/speech_track.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::speech {

std::uint64_t SpeechTrack::sampleAt(std::int64_t us) const noexcept {
  const std::int64_t rel = std::max<std::int64_t>(0, us - originUs());
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(rel) * 1e-6 * wav_.sampleRate()));
}

std::int64_t SpeechTrack::nextStartUs(std::int64_t) noexcept {
  return originUs() + static_cast<std::int64_t>(std::llround(static_cast<double>(wav_.samples()) *
                                                             1e6 / wav_.sampleRate()));
}

Result<void> SpeechTrack::play(std::span<const std::int16_t> pcm, std::int64_t startUs,
                               const std::atomic<bool>& cut) {
  const std::uint64_t at = sampleAt(startUs);
  if (at > wav_.samples()) {
    if (auto s = wav_.writeSilence(at - wav_.samples()); !s) return s;
  }
  if (cut.load(std::memory_order_acquire)) return {};
  return wav_.write(pcm);
}

Result<void> SpeechTrack::finish(std::int64_t endUs) {
  const std::uint64_t end = sampleAt(endUs);
  if (end > wav_.samples()) {
    if (auto s = wav_.writeSilence(end - wav_.samples()); !s) return s;
  }
  return wav_.close();
}

double SpeechTrack::seconds() const noexcept {
  return static_cast<double>(wav_.samples()) / wav_.sampleRate();
}

}  // namespace tandem::speech
