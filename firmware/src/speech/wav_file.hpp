#pragma once
// A WAV file of mono 16-bit PCM (RIFF, little-endian), written as it goes: the header's sizes are
// filled in by close().
// \context one thread at a time.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/result.hpp"

namespace tandem::speech {

class WavWriter {
 public:
  static Result<WavWriter> create(const std::string& path, int sampleRate);

  Result<void> write(std::span<const std::int16_t> samples);
  Result<void> writeSilence(std::uint64_t samples);
  Result<void> close();
  std::uint64_t samples() const noexcept { return samples_; }
  int sampleRate() const noexcept { return rate_; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
  };
  WavWriter(std::FILE* f, std::string path, int rate) : file_(f), path_(std::move(path)), rate_(rate) {}
  std::unique_ptr<std::FILE, Closer> file_;
  std::string path_;
  int rate_ = 0;
  std::uint64_t samples_ = 0;
};

// The samples and rate of a mono 16-bit PCM WAV file (what WavWriter writes).
struct WavData {
  int sampleRate = 0;
  std::vector<std::int16_t> samples;
};
Result<WavData> readWav(const std::string& path);

}  // namespace tandem::speech
