#pragma once
// The frame loop's time base (a Clock of core/base/clock.hpp's family), injectable so that tests
// run the whole kiosk faster than real time. Three users: the loop waits for its descriptors or a deadline (wait), source threads sleep until
// their next frame is due (sleepUntil), and everyone reads the time (nowUs, microseconds from an
// arbitrary start).
//  - SteadyClock: real time; wait() arms a timerfd at the deadline and polls it with the other
//    descriptors, so one poll() serves sensors, screen, inputs and the timer.
//  - SimulatedClock: time moves only when nothing can happen any more at the present instant:
//    no descriptor is ready and every registered producer thread sleeps; it then jumps to the
//    earliest deadline or wake-up. Deterministic in what each stage sees, and fast.
// \context nowUs() from any thread; wait() from the loop thread only; sleepUntil() from producer
// threads, each with the token registerProducer() gave it. None of them allocates.

#include <poll.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <span>

#include "core/base/clock.hpp"

namespace tandem::loop {

// Frame arrivals, latency, stage timings and watchdog gaps stay on real time (monotonicNowNs()),
// also under SimulatedClock.
class Clock : public tandem::Clock {
 public:
  // Waits until one of fds is ready (poll's revents filled in) or the clock reaches deadlineUs.
  // Returns poll's count: 0 at the deadline, -1 on a poll error (errno kept).
  virtual int wait(std::span<pollfd> fds, std::int64_t deadlineUs) noexcept = 0;

  // Producer threads: a token for sleepUntil (at most kMaxProducers at once).
  virtual int registerProducer() noexcept = 0;
  virtual void unregisterProducer(int token) noexcept = 0;
  // Sleeps until the clock reaches us or stop becomes true (then returns false). Call wake() after
  // setting stop.
  virtual bool sleepUntil(int token, std::int64_t us, const std::atomic<bool>& stop) noexcept = 0;
  virtual void wake() noexcept = 0;

  // Work handed to another thread holds the time where it is until released (SimulatedClock: the
  // time does not move on while any hold is taken; one release per hold, from any thread).
  // Lock-free, unlike the producers' calls: the loop's step takes a hold and never waits on a
  // lock that a thread off the processor may hold. No-ops on real time.
  virtual void hold() noexcept {}
  virtual void release() noexcept {}

  static constexpr int kMaxProducers = 16;
};

class SteadyClock final : public Clock {
 public:
  SteadyClock();
  ~SteadyClock() override;
  SteadyClock(const SteadyClock&) = delete;
  SteadyClock& operator=(const SteadyClock&) = delete;

  std::int64_t nowUs() const noexcept override;
  int wait(std::span<pollfd> fds, std::int64_t deadlineUs) noexcept override;
  int registerProducer() noexcept override { return 0; }
  void unregisterProducer(int) noexcept override {}
  bool sleepUntil(int token, std::int64_t us, const std::atomic<bool>& stop) noexcept override;
  void wake() noexcept override;

 private:
  std::int64_t originNs_ = 0;  // CLOCK_MONOTONIC at construction
  int timerFd_ = -1;
  std::array<pollfd, 33> fds_{};  // the caller's descriptors and the timer
  std::mutex mutex_;
  std::condition_variable cv_;
};

class SimulatedClock final : public Clock {
 public:
  explicit SimulatedClock(std::int64_t startUs = 0) : now_(startUs) {}

  std::int64_t nowUs() const noexcept override { return now_.load(std::memory_order_acquire); }
  int wait(std::span<pollfd> fds, std::int64_t deadlineUs) noexcept override;
  int registerProducer() noexcept override;
  void unregisterProducer(int token) noexcept override;
  bool sleepUntil(int token, std::int64_t us, const std::atomic<bool>& stop) noexcept override;
  void wake() noexcept override;
  void hold() noexcept override { holds_.fetch_add(1, std::memory_order_acq_rel); }
  void release() noexcept override { holds_.fetch_sub(1, std::memory_order_acq_rel); }

 private:
  enum class Producer : std::uint8_t { Free, Working, Sleeping };
  std::atomic<std::int64_t> now_;
  std::atomic<int> holds_{0};  // read by wait() like a Working producer, without the lock
  std::mutex mutex_;
  std::condition_variable cv_;
  std::array<Producer, kMaxProducers> producers_{};
  std::array<std::int64_t, kMaxProducers> wakeAt_{};
};

}  // namespace tandem::loop
