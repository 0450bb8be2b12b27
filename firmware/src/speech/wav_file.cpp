#include "speech/wav_file.hpp"

#include <array>
#include <cerrno>
#include <cstring>
#include <limits>
#include <vector>

namespace tandem::speech {

namespace {

constexpr std::size_t kHeaderBytes = 44;

void putLe(std::uint8_t* p, std::uint32_t v, int bytes) noexcept {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint32_t getLe(const std::uint8_t* p, int bytes) noexcept {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

std::array<std::uint8_t, kHeaderBytes> header(int rate, std::uint64_t samples) noexcept {
  std::array<std::uint8_t, kHeaderBytes> h{};
  const auto data = static_cast<std::uint32_t>(samples * 2);
  std::memcpy(h.data(), "RIFF", 4);
  putLe(h.data() + 4, 36 + data, 4);
  std::memcpy(h.data() + 8, "WAVEfmt ", 8);
  putLe(h.data() + 16, 16, 4);  // the fmt chunk's size
  putLe(h.data() + 20, 1, 2);   // PCM
  putLe(h.data() + 22, 1, 2);   // mono
  putLe(h.data() + 24, static_cast<std::uint32_t>(rate), 4);
  putLe(h.data() + 28, static_cast<std::uint32_t>(rate) * 2, 4);  // bytes a second
  putLe(h.data() + 32, 2, 2);                                     // bytes a frame
  putLe(h.data() + 34, 16, 2);                                    // bits a sample
  std::memcpy(h.data() + 36, "data", 4);
  putLe(h.data() + 40, data, 4);
  return h;
}

}  // namespace

Result<WavWriter> WavWriter::create(const std::string& path, int sampleRate) {
  if (sampleRate <= 0) return fail(ErrorCode::InvalidArgument, "a WAV file needs a sample rate");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return fail(ErrorCode::Io, path + ": " + std::strerror(errno));
  WavWriter w(f, path, sampleRate);
  const auto h = header(sampleRate, 0);
  if (std::fwrite(h.data(), 1, h.size(), f) != h.size())
    return fail(ErrorCode::Io, path + ": cannot be written");
  return w;
}

Result<void> WavWriter::write(std::span<const std::int16_t> samples) {
  if (!file_) return fail(ErrorCode::InvalidArgument, path_ + ": already closed");
  // The RIFF sizes are 32-bit: about 27 hours of 22 kHz mono, far beyond a session.
  if (samples_ + samples.size() > std::numeric_limits<std::uint32_t>::max() / 2 - kHeaderBytes)
    return fail(ErrorCode::InvalidArgument, path_ + ": longer than a WAV file holds");
  std::vector<std::uint8_t> bytes(samples.size() * 2);
  for (std::size_t i = 0; i < samples.size(); ++i)
    putLe(bytes.data() + 2 * i, static_cast<std::uint16_t>(samples[i]), 2);
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_.get()) != bytes.size())
    return fail(ErrorCode::Io, path_ + ": cannot be written");
  samples_ += samples.size();
  return {};
}

Result<void> WavWriter::writeSilence(std::uint64_t samples) {
  const std::vector<std::int16_t> zeros(4096, 0);
  while (samples > 0) {
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(samples, zeros.size()));
    if (auto w = write(std::span(zeros.data(), n)); !w) return w;
    samples -= n;
  }
  return {};
}

Result<void> WavWriter::close() {
  if (!file_) return {};
  const auto h = header(rate_, samples_);
  const bool ok = std::fseek(file_.get(), 0, SEEK_SET) == 0 &&
                  std::fwrite(h.data(), 1, h.size(), file_.get()) == h.size();
  const bool closed = std::fclose(file_.release()) == 0;
  if (!ok || !closed) return fail(ErrorCode::Io, path_ + ": cannot be written");
  return {};
}

Result<WavData> readWav(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return fail(ErrorCode::NotFound, path + ": " + std::strerror(errno));
  std::vector<std::uint8_t> bytes;
  std::array<std::uint8_t, 65536> chunk{};
  for (std::size_t n; (n = std::fread(chunk.data(), 1, chunk.size(), f)) > 0;)
    bytes.insert(bytes.end(), chunk.data(), chunk.data() + n);
  std::fclose(f);
  if (bytes.size() < kHeaderBytes || std::memcmp(bytes.data(), "RIFF", 4) != 0 ||
      std::memcmp(bytes.data() + 8, "WAVEfmt ", 8) != 0 ||
      std::memcmp(bytes.data() + 36, "data", 4) != 0 || getLe(bytes.data() + 20, 2) != 1 ||
      getLe(bytes.data() + 22, 2) != 1 || getLe(bytes.data() + 34, 2) != 16)
    return fail(ErrorCode::BadInput, path + ": not a mono 16-bit PCM WAV file");
  const std::uint32_t data = getLe(bytes.data() + 40, 4);
  if (data > bytes.size() - kHeaderBytes)
    return fail(ErrorCode::BadInput, path + ": shorter than its header says");
  WavData w;
  w.sampleRate = static_cast<int>(getLe(bytes.data() + 24, 4));
  w.samples.resize(data / 2);
  for (std::size_t i = 0; i < w.samples.size(); ++i)
    w.samples[i] = static_cast<std::int16_t>(getLe(bytes.data() + kHeaderBytes + 2 * i, 2));
  return w;
}

}  // namespace tandem::speech
