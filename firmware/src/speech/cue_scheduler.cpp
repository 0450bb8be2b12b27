#include "speech/cue_scheduler.hpp"

#include <limits>

namespace tandem::speech {

const char* cueFateName(CueFate f) noexcept {
  switch (f) {
    case CueFate::Spoken:
      return "spoken";
    case CueFate::Stale:
      return "stale";
    case CueFate::Superseded:
      return "superseded";
    case CueFate::QueueFull:
      return "queue full";
    case CueFate::Hushed:
      return "muted";
    case CueFate::Unsaid:
      return "unsaid";
  }
  return "?";
}

bool CueScheduler::add(const SpokenCue& c) noexcept {
  if (count_ == pending_.size()) return false;
  pending_[count_++] = c;
  return true;
}

std::int64_t CueScheduler::earliestUs() const noexcept {
  std::int64_t t = std::numeric_limits<std::int64_t>::max();
  for (std::size_t i = 0; i < count_; ++i) t = std::min(t, pending_[i].atUs);
  return t;
}

void CueScheduler::drop(std::size_t i, CueFate why) noexcept {
  if (droppedCount_ < dropped_.size()) dropped_[droppedCount_++] = {pending_[i], why};
  pending_[i] = pending_[--count_];
}

void CueScheduler::clear(CueFate why) noexcept {
  droppedCount_ = 0;
  while (count_ > 0) drop(count_ - 1, why);
}

bool CueScheduler::pick(std::int64_t startUs, SpokenCue& out) noexcept {
  droppedCount_ = 0;
  for (std::size_t i = 0; i < count_;) {
    const SpokenCue& c = pending_[i];
    if (c.atUs <= startUs && startUs - c.atUs > maxWaitUs(c.priority))
      drop(i, CueFate::Stale);
    else
      ++i;
  }
  std::size_t best = count_;
  for (std::size_t i = 0; i < count_; ++i) {
    const SpokenCue& c = pending_[i];
    if (c.atUs > startUs) continue;  // not shown yet at that moment
    if (best == count_ || c.priority > pending_[best].priority ||
        (c.priority == pending_[best].priority && c.id > pending_[best].id))
      best = i;
  }
  if (best == count_) return false;
  out = pending_[best];
  pending_[best] = pending_[--count_];
  for (std::size_t i = 0; i < count_;) {
    if (pending_[i].priority == out.priority && pending_[i].atUs <= startUs)
      drop(i, CueFate::Superseded);
    else
      ++i;
  }
  return true;
}

}  // namespace tandem::speech
