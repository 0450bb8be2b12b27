#pragma once
// A stage's work out on its worker holds the loop's time (Clock::hold) until the loop has it
// back. On the simulated clock of the offline runs (`tandem demo --fast`, `tandem routines make`)
// the kiosk's time then stands while a calibration is solved or a session closed, as it stands
// while the screen draws: the countdown, the session and the person's performance on the
// sensors' frames start at the same instant on every run, however long the worker took on a
// loaded machine. On real time a hold is a no-op and the kiosk goes on while the worker works.
// \context the loop thread.

#include "loop/clock.hpp"

namespace tandem::loop {

class TimeHold {
 public:
  TimeHold() = default;
  ~TimeHold() { whileBusy(false); }
  TimeHold(const TimeHold&) = delete;
  TimeHold& operator=(const TimeHold&) = delete;

  void configure(Clock& clock) noexcept { clock_ = &clock; }
  // Holds the time while the worker is busy and releases it once it is not: one hold at most.
  void whileBusy(bool busy) noexcept {
    if (clock_ == nullptr || busy == held_) return;
    if (busy)
      clock_->hold();
    else
      clock_->release();
    held_ = busy;
  }
  bool held() const noexcept { return held_; }

 private:
  Clock* clock_ = nullptr;
  bool held_ = false;
};

}  // namespace tandem::loop
