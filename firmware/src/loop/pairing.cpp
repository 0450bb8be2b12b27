#include "loop/pairing.hpp"

#include <algorithm>

#include "loop/clock.hpp"

namespace tandem::loop {

const Skeleton& absentSkeleton() noexcept {
  static const Skeleton s{};  // zero positions, every state NotTracked
  return s;
}

void FramePairing::configure(std::size_t sensors, std::int64_t periodUs,
                             std::int64_t waitUs) noexcept {
  sensors_ = std::min(sensors, kMaxSensors);
  periodUs_ = periodUs;
  waitUs_ = waitUs;
  latest_ = {};
}

void FramePairing::offer(std::size_t s, const Skeleton& skeleton, std::int64_t nowUs,
                         std::int64_t arrivalNs) noexcept {
  if (s >= sensors_) return;
  Latest& l = latest_[s];
  l.skeleton = skeleton;
  l.seenUs = nowUs;
  l.arrivalNs = arrivalNs;
  l.fresh = true;
  l.any = true;
}

bool FramePairing::ready(std::uint32_t present, std::int64_t nowUs) const noexcept {
  bool anyFresh = false, allFresh = true;
  std::int64_t firstSeen = kNever;
  for (std::size_t s = 0; s < sensors_; ++s) {
    const Latest& l = latest_[s];
    if (l.fresh) {
      anyFresh = true;
      firstSeen = std::min(firstSeen, l.seenUs);
    } else if (present & (1u << s)) {
      allFresh = false;
    }
  }
  if (!anyFresh) return false;
  return allFresh || nowUs >= firstSeen + waitUs_;
}

std::int64_t FramePairing::deadlineUs() const noexcept {
  std::int64_t firstSeen = kNever;
  for (std::size_t s = 0; s < sensors_; ++s)
    if (latest_[s].fresh) firstSeen = std::min(firstSeen, latest_[s].seenUs);
  return firstSeen == kNever ? kNever : firstSeen + waitUs_;
}

std::uint32_t FramePairing::take(std::span<Skeleton> out,
                                 std::int64_t& earliestArrivalNs) noexcept {
  std::int64_t newest = std::numeric_limits<std::int64_t>::min();
  for (std::size_t s = 0; s < sensors_; ++s)
    if (latest_[s].fresh) newest = std::max(newest, latest_[s].skeleton.timestampUs);
  std::uint32_t included = 0;
  earliestArrivalNs = kNever;
  for (std::size_t s = 0; s < sensors_ && s < out.size(); ++s) {
    Latest& l = latest_[s];
    // Within one frame period of the newest (SPEC §1 step 3); an older frame is left out.
    const bool matches = l.any && newest - l.skeleton.timestampUs < periodUs_;
    if (matches) {
      out[s] = l.skeleton;
      included |= 1u << s;
      if (l.fresh) earliestArrivalNs = std::min(earliestArrivalNs, l.arrivalNs);
    } else {
      out[s] = absentSkeleton();
    }
    l.fresh = false;
  }
  return included;
}

}  // namespace tandem::loop
