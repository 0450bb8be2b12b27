#pragma once
// What one step of the loop cost and what the machine took from it: its real time
// (CLOCK_MONOTONIC), the processor time the loop's thread spent in it (CLOCK_THREAD_CPUTIME_ID),
// and the times the thread gave the processor up of its own accord (getrusage's voluntary
// context switches: a wait on a descriptor, a lock or the disk). A step waits on nothing, so
// with no voluntary switch its real time less its processor time is time spent ready to run in
// the run queue: on a loaded machine a long step with little processor time is the machine's,
// not the code's.
// \context the thread whose steps are measured (the thread clocks are that thread's).

#include <sys/resource.h>
#include <time.h>

#include <cstdint>

#include "core/base/clock.hpp"

namespace tandem::loop {

struct StepCost {
  std::int64_t wallNs = 0;
  std::int64_t cpuNs = 0;
  std::int64_t blocks = 0;  // voluntary context switches
  // Real time off the processor: the run queue's, when blocks == 0.
  std::int64_t offCpuNs() const noexcept { return wallNs > cpuNs ? wallNs - cpuNs : 0; }
};

inline std::int64_t threadCpuNowNs() noexcept {
  timespec t{};
  if (::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t) != 0) return 0;
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

inline std::int64_t threadVoluntarySwitches() noexcept {
  rusage u{};
  if (::getrusage(RUSAGE_THREAD, &u) != 0) return 0;
  return u.ru_nvcsw;
}

// Started where the step starts (the poll's return), read where it ends; two system calls each.
class StepMeter {
 public:
  void start() noexcept {
    wall0_ = monotonicNowNs();
    cpu0_ = threadCpuNowNs();
    blocks0_ = threadVoluntarySwitches();
  }
  StepCost elapsed() const noexcept {
    StepCost c;
    c.cpuNs = threadCpuNowNs() - cpu0_;
    c.blocks = threadVoluntarySwitches() - blocks0_;
    c.wallNs = monotonicNowNs() - wall0_;
    return c;
  }
  std::int64_t startNs() const noexcept { return wall0_; }

 private:
  std::int64_t wall0_ = 0, cpu0_ = 0, blocks0_ = 0;
};

}  // namespace tandem::loop
