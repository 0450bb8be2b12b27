#pragma once
// The frame loop's cues to the speech thread: a single-producer single-consumer ring of fixed
// capacity, allocated once. The loop never waits: a full ring refuses the cue (the caller counts
// it); the reader is woken through an atomic counter (a futex wake, no lock).
// \context push() from one thread (the loop), pop() and waitFor() from another (the speaker).

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "speech/spoken_cue.hpp"

namespace tandem::speech {

class CueQueue {
 public:
  static constexpr std::size_t kCapacity = 16;  // a power of two

  bool push(const SpokenCue& c) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    if (tail - head_.load(std::memory_order_acquire) >= kCapacity) return false;
    ring_[tail & (kCapacity - 1)] = c;
    tail_.store(tail + 1, std::memory_order_release);
    wake();
    return true;
  }
  bool pop(SpokenCue& out) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    if (head == tail_.load(std::memory_order_acquire)) return false;
    out = ring_[head & (kCapacity - 1)];
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  // The reader's wait: returns once signal() differs from seen.
  std::uint64_t signal() const noexcept { return signal_.load(std::memory_order_acquire); }
  void waitFor(std::uint64_t seen) const noexcept { signal_.wait(seen, std::memory_order_acquire); }
  void wake() noexcept {
    signal_.fetch_add(1, std::memory_order_release);
    signal_.notify_one();
  }

 private:
  std::array<SpokenCue, kCapacity> ring_{};
  std::atomic<std::uint64_t> head_{0};  // next to read
  std::atomic<std::uint64_t> tail_{0};  // next to write
  std::atomic<std::uint64_t> signal_{0};
};

}  // namespace tandem::speech
