#pragma once
// Pairing (SPEC §1 step 3): the latest frame of each sensor, matched by timestamp. A fused frame is
// made when every sensor that is present has a new frame, or when the first new frame has waited
// `wait` (half a frame period by default: a late sensor cannot hold the others back by more) with
// what has come. A sensor whose latest frame is more than one frame period older than the newest
// is left out of that fused frame (NotTracked), as is a sensor that is not present.
// \context configure() at start; the rest from the loop (fixed arrays, no allocation).

#include <array>
#include <cstdint>
#include <span>

#include "core/calibration.hpp"
#include "core/skeleton.hpp"

namespace tandem::loop {

class FramePairing {
 public:
  void configure(std::size_t sensors, std::int64_t periodUs, std::int64_t waitUs) noexcept;

  // A new skeleton of sensor s (its timestamp on the sensors' clock), seen at loop time nowUs.
  void offer(std::size_t s, const Skeleton& skeleton, std::int64_t nowUs,
             std::int64_t arrivalNs) noexcept;

  // present: which sensors count as there (bit s).
  bool ready(std::uint32_t present, std::int64_t nowUs) const noexcept;
  // When ready() would become true by waiting; kNever when no new frame waits.
  std::int64_t deadlineUs() const noexcept;

  // Takes the fused set: out[s] is sensor s's skeleton or all NotTracked; returns the sensors
  // included (bits) and the earliest arrival among them.
  std::uint32_t take(std::span<Skeleton> out, std::int64_t& earliestArrivalNs) noexcept;

  std::size_t sensors() const noexcept { return sensors_; }

 private:
  struct Latest {
    Skeleton skeleton;
    std::int64_t seenUs = 0;
    std::int64_t arrivalNs = 0;
    bool fresh = false;
    bool any = false;
  };
  std::size_t sensors_ = 0;
  std::int64_t periodUs_ = 33'333;
  std::int64_t waitUs_ = 16'667;
  std::array<Latest, kMaxSensors> latest_{};
};

// A skeleton with every joint NotTracked (a sensor left out of a fused frame).
const Skeleton& absentSkeleton() noexcept;

}  // namespace tandem::loop
