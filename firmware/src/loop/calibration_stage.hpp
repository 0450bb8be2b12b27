#pragma once
// Calibration collection (SPEC §5): while the kiosk collects, the fused frames in which every
// sensor sees the user (minTrackedJoints or more joints tracked) go to the Calibrator; the solve
// runs on the calibration worker with the sensors' identities as they are when it is asked (who
// is on each port now, and its gravity), and its result, when still awaited, is installed for
// voting and stored under those identities. A refused solve keeps its reason for the screen.
// \context configure() at create (allocates); the rest from the loop (no allocation).

#include <array>
#include <memory>
#include <optional>
#include <string>

#include "loop/calibration_worker.hpp"
#include "loop/stage.hpp"
#include "loop/time_hold.hpp"

namespace tandem::loop {

class CalibrationStage final : public PipelineStage {
 public:
  void configure(const LoopContext& loop);
  // A calibration restored from the store, with each sensor's gravity then (nullopt: unknown).
  void restore(const Calibration& c, std::span<const std::optional<Vec3>> gravityThen,
               LoopContext& loop) noexcept;

  void onFrame(FrameContext& frame, LoopContext& loop) noexcept override;
  void onActions(kiosk::Actions actions, std::int64_t nowUs, LoopContext& loop) noexcept override;
  int fd() const noexcept override { return worker_->fd(); }
  void onReady(std::int64_t nowUs, LoopContext& loop) noexcept override;

  std::size_t framesCollected() const noexcept { return calibrator_->frames(); }
  // Per sensor: the collected frames that saw the user (who was not seen, on failure).
  const std::array<std::size_t, kMaxSensors>& seenFrames() const noexcept { return seen_; }
  float residualMm() const noexcept { return residualMm_; }  // the worst of the last install
  const std::string& refusal() const noexcept { return reason_; }

 private:
  void install(const CalibrationWorker::Solved& solved, LoopContext& loop,
               std::int64_t nowUs) noexcept;
  bool seesUser(const Skeleton& s, const LoopContext& loop) const noexcept;

  std::optional<Calibrator> calibrator_;
  std::unique_ptr<CalibrationWorker> worker_;
  TimeHold solving_;  // the loop's time stands while a solve is out (loop/time_hold.hpp)
  SensorIdentities asking_;  // the sensors as the next solve is asked (reserved at configure)
  std::array<std::size_t, kMaxSensors> seen_{};
  float residualMm_ = 0;
  std::string reason_;  // capacity fixed at configure
};

}  // namespace tandem::loop
