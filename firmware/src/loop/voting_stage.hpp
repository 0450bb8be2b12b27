#pragma once
// Voting (SPEC §1 step 5, §6): once the box is calibrated, each usable sensor's skeleton of the
// fused frame goes into the main sensor's frame, the sensors vote one skeleton, and the user is
// that skeleton in the body frame. A sensor left out, not present, or whose calibration is void
// takes no part. The frame's voted and user point here afterwards.
// \context from the loop (no allocation; the solver is configured anew, without allocating, for
// each calibration installed).

#include <array>

#include "core/voting.hpp"
#include "loop/stage.hpp"

namespace tandem::loop {

class VotingStage final : public PipelineStage {
 public:
  void onFrame(FrameContext& frame, LoopContext& loop) noexcept override;

  const Skeleton& userInBodyFrame() const noexcept { return user_; }

 private:
  VotingSolver solver_;
  std::uint32_t version_ = 0;                   // of the calibration the solver was configured for
  std::array<Skeleton, kMaxSensors> inMain_{};  // the fused set in the main sensor's frame
  Skeleton user_;                               // voted, in the body frame
};

}  // namespace tandem::loop
