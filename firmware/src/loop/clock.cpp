#include "loop/clock.hpp"

#include <sys/timerfd.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>

namespace tandem::loop {

SteadyClock::SteadyClock()
    : originNs_(monotonicNowNs()),
      timerFd_(timerfd_create(CLOCK_MONOTONIC, TFD_CLOEXEC | TFD_NONBLOCK)) {}

SteadyClock::~SteadyClock() {
  if (timerFd_ >= 0) close(timerFd_);
}

std::int64_t SteadyClock::nowUs() const noexcept {
  return (monotonicNowNs() - originNs_) / 1000;
}

int SteadyClock::wait(std::span<pollfd> fds, std::int64_t deadlineUs) noexcept {
  const std::size_t n = std::min(fds.size(), fds_.size() - 1);
  std::copy_n(fds.begin(), n, fds_.begin());
  int timeoutMs = -1;
  pollfd& timer = fds_[n];
  timer = {-1, POLLIN, 0};
  if (deadlineUs != kNever) {
    if (timerFd_ >= 0) {
      // Absolute on CLOCK_MONOTONIC: no drift from computing a relative timeout.
      const std::int64_t atNs = originNs_ + std::max<std::int64_t>(deadlineUs, 1) * 1000;
      itimerspec spec{};
      spec.it_value.tv_sec = static_cast<time_t>(atNs / 1'000'000'000);
      spec.it_value.tv_nsec = static_cast<long>(atNs % 1'000'000'000);
      timerfd_settime(timerFd_, TFD_TIMER_ABSTIME, &spec, nullptr);
      timer.fd = timerFd_;
    } else {
      timeoutMs =
          static_cast<int>(std::clamp<std::int64_t>((deadlineUs - nowUs() + 999) / 1000, 0, 1000));
    }
  }
  int r = poll(fds_.data(), static_cast<nfds_t>(n + 1), timeoutMs);
  if (r > 0 && timer.fd >= 0 && (timer.revents & POLLIN)) {
    std::uint64_t expirations = 0;
    [[maybe_unused]] const auto got = read(timerFd_, &expirations, sizeof expirations);
    --r;
  }
  for (std::size_t i = 0; i < n; ++i) fds[i].revents = fds_[i].revents;
  return r;
}

bool SteadyClock::sleepUntil(int, std::int64_t us, const std::atomic<bool>& stop) noexcept {
  std::unique_lock lock(mutex_);
  const auto until = monotonicNow() + std::chrono::microseconds(us - nowUs());
  cv_.wait_until(lock, until, [&] { return stop.load() || nowUs() >= us; });
  return !stop.load();
}

void SteadyClock::wake() noexcept {
  { std::lock_guard lock(mutex_); }
  cv_.notify_all();
}

int SimulatedClock::registerProducer() noexcept {
  std::lock_guard lock(mutex_);
  for (int i = 0; i < kMaxProducers; ++i) {
    if (producers_[static_cast<std::size_t>(i)] == Producer::Free) {
      producers_[static_cast<std::size_t>(i)] = Producer::Working;
      return i;
    }
  }
  return -1;
}

void SimulatedClock::unregisterProducer(int token) noexcept {
  if (token < 0) return;
  {
    std::lock_guard lock(mutex_);
    producers_[static_cast<std::size_t>(token)] = Producer::Free;
  }
  cv_.notify_all();
}

bool SimulatedClock::sleepUntil(int token, std::int64_t us,
                                const std::atomic<bool>& stop) noexcept {
  if (token < 0) return false;
  const auto k = static_cast<std::size_t>(token);
  std::unique_lock lock(mutex_);
  if (now_.load() >= us || stop.load()) return !stop.load();
  producers_[k] = Producer::Sleeping;
  wakeAt_[k] = us;
  cv_.notify_all();  // the loop may be waiting for every producer to be idle
  // The loop marks us Working again when it moves the time to our wake-up (so that it cannot move
  // past it before we ran).
  cv_.wait(lock, [&] { return stop.load() || producers_[k] == Producer::Working; });
  producers_[k] = Producer::Working;
  return !stop.load();
}

void SimulatedClock::wake() noexcept {
  { std::lock_guard lock(mutex_); }
  cv_.notify_all();
}

int SimulatedClock::wait(std::span<pollfd> fds, std::int64_t deadlineUs) noexcept {
  for (;;) {
    int r = poll(fds.data(), static_cast<nfds_t>(fds.size()), 0);
    if (r != 0) return r;
    std::unique_lock lock(mutex_);
    const bool busy = holds_.load(std::memory_order_acquire) > 0 ||
                      std::any_of(producers_.begin(), producers_.end(),
                                  [](Producer p) { return p == Producer::Working; });
    if (busy) {
      // A producer is rendering the present instant's frame, or work held the time: wait
      // (really) for it to publish, to go to sleep or to be released.
      lock.unlock();
      r = poll(fds.data(), static_cast<nfds_t>(fds.size()), 2);
      if (r != 0) return r;
      continue;
    }
    // Idle now, but a producer may have published (its descriptor written) and gone to sleep
    // since the poll above: looked at again under the lock, before the time moves past it.
    r = poll(fds.data(), static_cast<nfds_t>(fds.size()), 0);
    if (r != 0) return r;
    const std::int64_t now = now_.load();
    if (now >= deadlineUs) return 0;
    std::int64_t next = deadlineUs;
    for (std::size_t k = 0; k < producers_.size(); ++k) {
      if (producers_[k] == Producer::Sleeping) next = std::min(next, wakeAt_[k]);
    }
    if (next == kNever) return 0;  // nothing will ever happen: do not spin
    now_.store(std::max(now, next), std::memory_order_release);
    bool woke = false;
    for (std::size_t k = 0; k < producers_.size(); ++k) {
      if (producers_[k] == Producer::Sleeping && wakeAt_[k] <= now_.load()) {
        producers_[k] = Producer::Working;
        woke = true;
      }
    }
    lock.unlock();
    if (woke) cv_.notify_all();
    if (now_.load() >= deadlineUs) return 0;
  }
}

}  // namespace tandem::loop
