#pragma once
// Frames of the off-screen backend to PNG files without slowing the loop (DESIGN.md "Threads":
// slow work off the loop through bounded queues): the loop copies a shown frame's pixels into one
// of a few buffers made at start, and a writer thread encodes and writes it. With no free buffer
// the frame is skipped and counted, never waited for.
// \context capture() from the loop thread (which holds the GL context); the writer thread apart.

#include <array>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "display/offscreen_backend.hpp"

namespace tandem::app {

class PngTap {
 public:
  static constexpr std::size_t kBuffers = 4;

  PngTap(display::OffscreenBackend& backend, std::string dir);
  ~PngTap();  // finish()
  // Writes what is queued, then stops the writer.
  void finish();
  PngTap(const PngTap&) = delete;
  PngTap& operator=(const PngTap&) = delete;

  // The frame now shown, to DIR/name (e.g. "frame-000120.png"); false when skipped.
  bool capture(const char* name) noexcept;
  std::uint64_t written() const noexcept { return written_; }
  std::uint64_t skipped() const noexcept { return skipped_; }
  std::uint64_t failed() const noexcept { return failed_; }

 private:
  struct Job {
    std::vector<std::uint8_t> rgba;
    std::array<char, 64> name{};
    bool queued = false;
  };
  void run();

  display::OffscreenBackend& backend_;
  std::string dir_;
  std::array<Job, kBuffers> jobs_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool quit_ = false;
  std::uint64_t written_ = 0, skipped_ = 0, failed_ = 0;
  std::thread thread_;
};

}  // namespace tandem::app
