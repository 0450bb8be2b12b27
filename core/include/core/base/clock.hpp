#pragma once
// The tree's one clock family. Every time on the box is CLOCK_MONOTONIC (std::chrono::steady_clock
// reads it on Linux): sensor frame stamps, button edges, latencies, watchdog gaps. A Clock is a
// time base over it in microseconds from an arbitrary start: real (MonotonicClock), moved by hand
// (ManualClock), or the frame loop's own, which can also wait and run faster than real time
// (loop::Clock, loop::SimulatedClock in firmware/).
// \context nowUs() from any thread; none of them blocks or allocates.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <limits>

namespace tandem {

// A deadline that never comes.
inline constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();

// CLOCK_MONOTONIC as a std::chrono time point, for deadlines that are sums of std::chrono durations
// (the Kinect driver's retries and timeouts, the KMS backend's probes and page-flip ages: their
// units checked by the type) or that a condition variable waits for. monotonicNowUs() below is the
// same clock's count, so a deadline and a frame stamp agree.
using MonotonicTime = std::chrono::steady_clock::time_point;
inline MonotonicTime monotonicNow() noexcept { return std::chrono::steady_clock::now(); }

// CLOCK_MONOTONIC: real time, also when a simulated clock runs the loop.
inline std::int64_t monotonicNowNs() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(monotonicNow().time_since_epoch())
      .count();
}
inline std::int64_t monotonicNowUs() noexcept { return monotonicNowNs() / 1000; }

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t nowUs() const noexcept = 0;
};

// Real time since construction.
class MonotonicClock final : public Clock {
 public:
  std::int64_t nowUs() const noexcept override { return (monotonicNowNs() - originNs_) / 1000; }
  std::int64_t originNs() const noexcept { return originNs_; }

 private:
  std::int64_t originNs_ = monotonicNowNs();
};

// Stepped by hand (tests, `tandem simulate`).
class ManualClock final : public Clock {
 public:
  explicit ManualClock(std::int64_t startUs = 0) : now_(startUs) {}
  std::int64_t nowUs() const noexcept override { return now_.load(); }
  void set(std::int64_t us) noexcept { now_.store(us); }
  void advance(std::int64_t us) noexcept { now_.fetch_add(us); }

 private:
  std::atomic<std::int64_t> now_;
};

}  // namespace tandem
