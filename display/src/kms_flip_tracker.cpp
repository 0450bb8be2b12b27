#include "kms_flip_tracker.hpp"

namespace tandem::display {

std::uint64_t FlipTracker::submitted(Buffer next, MonotonicTime now) noexcept {
  next_ = next;
  serial_ = ++lastSerial_;  // never 0: 0 marks "no flip" in the event's user data
  submittedAt_ = now;
  timeoutCounted_ = false;
  return serial_;
}

FlipTracker::Released FlipTracker::completed(std::uint64_t serial, bool byFence) noexcept {
  if (next_ == nullptr || serial != serial_) {
    ++counters_.strayEvents;
    return {};
  }
  Released r{onScreen_, nullptr};
  onScreen_ = next_;
  next_ = nullptr;
  serial_ = 0;
  ++counters_.flips;
  if (timeoutCounted_) ++counters_.lateEvents;
  if (byFence) ++counters_.fenceCompletions;
  return r;
}

FlipTracker::Released FlipTracker::modeset(Buffer next) noexcept {
  Released r{onScreen_, next_};
  onScreen_ = next;
  next_ = nullptr;
  serial_ = 0;
  return r;
}

FlipTracker::Released FlipTracker::forget() noexcept {
  Released r{onScreen_, next_};
  onScreen_ = nullptr;
  next_ = nullptr;
  serial_ = 0;
  return r;
}

void FlipTracker::noteOverdue() noexcept {
  if (next_ != nullptr && !timeoutCounted_) {
    timeoutCounted_ = true;
    ++counters_.timeouts;
  }
}

}  // namespace tandem::display
