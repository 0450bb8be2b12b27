#pragma once
// A single-slot latest-value buffer between one producer thread and the frame loop (DESIGN.md
// "Data flow"): a triple buffer. The producer fills back() and publishes; the loop takes the newest
// published value; a value replaced before the loop took it is a drop. Neither side ever waits.
// \context back()/publish() from the producer only; take()/front() from the loop only.

#include <array>
#include <atomic>
#include <cstdint>

namespace tandem::loop {

template <class T>
class LatestSlot {
 public:
  // Sizes every buffer alike (e.g. a depth image); before the threads start.
  template <class F>
  void configure(F&& init) {
    for (T& s : slots_) init(s);
  }

  T& back() noexcept { return slots_[back_]; }
  // Returns true when it replaced a value the loop had not taken (a drop).
  bool publish() noexcept {
    const std::uint32_t old = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = old & kIndex;
    return (old & kFresh) != 0;
  }

  bool take() noexcept {
    if ((middle_.load(std::memory_order_acquire) & kFresh) == 0) return false;
    front_ = middle_.exchange(front_, std::memory_order_acq_rel) & kIndex;
    return true;
  }
  const T& front() const noexcept { return slots_[front_]; }

 private:
  static constexpr std::uint32_t kFresh = 4;
  static constexpr std::uint32_t kIndex = 3;
  std::array<T, 3> slots_{};
  std::uint32_t back_ = 0;
  std::uint32_t front_ = 1;
  std::atomic<std::uint32_t> middle_{2};
};

}  // namespace tandem::loop
