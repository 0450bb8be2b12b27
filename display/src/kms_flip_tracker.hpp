#pragma once
// Which buffers the display holds (STYLE.md §9 after kmscube): the one on scan-out and the one
// whose page flip is in flight. A pure state machine fed what happened (a flip submitted, its
// event, a blocking modeset, the surfaces torn down), so the rules are tested without a screen.
//
// Invariants: a buffer the display may still read is never handed back to EGL: the buffer on
// scan-out is released only when the flip that replaces it has completed (its event, or its
// out-fence signalled), or when a blocking modeset has put another one on screen. At most one
// flip is in flight (the kernel refuses a second with EBUSY). Each flip carries a serial in the
// event's user data, so an event for a flip already completed or superseded is recognised and
// ignored (counted) instead of releasing a buffer early. A flip that outlives its timeout stays
// tracked: its late event completes it as usual, on this object's state, never on a dead one.
// \context The frame-loop thread.

#include <chrono>
#include <cstdint>

#include "core/base/clock.hpp"

namespace tandem::display {

class FlipTracker {
 public:
  using Buffer = void*;  // a locked gbm_bo in the backend; any non-null token in tests

  // What the caller must give back to EGL now (null entries: nothing).
  struct Released {
    Buffer first = nullptr;
    Buffer second = nullptr;
  };

  struct Counters {
    std::uint64_t flips = 0;        // completed flips
    std::uint64_t timeouts = 0;     // flips that outlived their timeout (each counted once)
    std::uint64_t lateEvents = 0;   // flips completed after their timeout
    std::uint64_t strayEvents = 0;  // events for no flip in flight (already done or superseded)
    std::uint64_t fenceCompletions = 0;  // flips completed by their out-fence before the event
  };

  explicit FlipTracker(std::chrono::milliseconds timeout) noexcept : timeout_(timeout) {}

  // A flip to `next` was accepted by the kernel at `now`; returns the serial it must carry.
  std::uint64_t submitted(Buffer next, MonotonicTime now) noexcept;
  // The flip with this serial is on screen (its event or its fence): returns the buffer it
  // replaced, to be released; nothing for a stray serial.
  Released completed(std::uint64_t serial, bool byFence = false) noexcept;
  // A blocking modeset put `next` on screen: after it returned the display reads nothing older,
  // so the previous buffer and any flip still in flight are released (that flip's event, if it
  // still comes, is stray).
  Released modeset(Buffer next) noexcept;
  // The surfaces are going away: everything is handed back; later events are stray.
  Released forget() noexcept;

  bool inFlight() const noexcept { return next_ != nullptr; }
  // In flight and past its timeout at `now`; counted once per flip by noteOverdue().
  bool overdue(MonotonicTime now) const noexcept {
    return next_ != nullptr && now - submittedAt_ >= timeout_;
  }
  void noteOverdue() noexcept;
  std::uint64_t inFlightSerial() const noexcept { return serial_; }
  // The serial the next submitted() will return (to put in the commit's user data).
  std::uint64_t nextSerial() const noexcept { return lastSerial_ + 1; }
  MonotonicTime submittedAt() const noexcept { return submittedAt_; }
  Buffer onScreen() const noexcept { return onScreen_; }
  Buffer pendingBuffer() const noexcept { return next_; }
  const Counters& counters() const noexcept { return counters_; }

 private:
  std::chrono::milliseconds timeout_;
  Buffer onScreen_ = nullptr;
  Buffer next_ = nullptr;  // the flip in flight, if any
  std::uint64_t serial_ = 0;
  std::uint64_t lastSerial_ = 0;
  MonotonicTime submittedAt_{};
  bool timeoutCounted_ = false;
  Counters counters_;
};

}  // namespace tandem::display
