#pragma once
// The sensors' side of the loop (SPEC §1 steps 1-3, §12): each source's newest frame taken,
// turned into a skeleton by its tracking stage and offered to pairing; a sensor that goes silent
// or says it is gone is lost, one that delivers again is back (its tracker starts afresh), and one
// moved (its gravity turned) or replaced (another serial on its port) since the calibration
// leaves the voting until the box is calibrated again.
// \context configure() at create (allocates the frames and trackers); the rest from the loop (no
// allocation).

#include <array>
#include <vector>

#include "loop/pairing.hpp"
#include "loop/stage.hpp"
#include "loop/tracking_stage.hpp"

namespace tandem::loop {

class SensorIntake {
 public:
  Result<void> configure(const LoopContext& loop);
  // Every sensor gets lostAfterUs from now to deliver its first frame.
  void start(std::int64_t nowUs) noexcept { lastFrameUs_.fill(nowUs); }

  // When the loop must look again without a descriptor: a source's next frame, a present
  // sensor's silence becoming a loss.
  std::int64_t deadlineUs(std::int64_t nowUs, const LoopContext& loop) const noexcept;
  // Takes each source's newest frame, tracks it and offers it to pairing.
  void take(std::int64_t nowUs, FramePairing& pairing, LoopContext& loop) noexcept;
  // Present sensors silent for lostAfterUs, or disconnected or failed, are lost.
  void checkPresence(std::int64_t nowUs, LoopContext& loop) noexcept;

  // Each sensor's latest skeleton, in its own frame (the calibration screen shows them).
  const Skeleton& lastSeen(std::size_t sensor) const noexcept { return lastSeen_[sensor]; }
  const TrackingStage& tracking(std::size_t sensor) const noexcept { return tracking_[sensor]; }

 private:
  void voidCalibration(std::size_t sensor, const char* why, std::int64_t nowUs,
                       LoopContext& loop) noexcept;

  std::vector<SensorFrame> frames_;  // one per sensor
  std::vector<TrackingStage> tracking_;
  std::array<Skeleton, kMaxSensors> lastSeen_{};
  std::array<std::int64_t, kMaxSensors> lastFrameUs_{};
};

}  // namespace tandem::loop
