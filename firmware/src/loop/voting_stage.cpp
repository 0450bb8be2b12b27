#include "loop/voting_stage.hpp"

#include "core/body_frame.hpp"
#include "loop/pairing.hpp"

namespace tandem::loop {

void VotingStage::onFrame(FrameContext& frame, LoopContext& loop) noexcept {
  const InstalledCalibration& installed = loop.calibrated;
  if (!installed.calibration) return;
  const Calibration& c = *installed.calibration;
  StageTimer t(loop.timings, Stage::Voting);
  if (version_ != installed.version) {
    solver_.configure(loop.sensors, c.limbLengths);
    version_ = installed.version;
  }
  for (std::size_t s = 0; s < loop.sensors; ++s) {
    const bool use = (frame.included & installed.usable & (1u << s)) != 0;
    inMain_[s] = use ? transformed(frame.perSensor[s], c.sensorToMain[s]) : absentSkeleton();
  }
  const Skeleton& voted = solver_.vote(std::span<const Skeleton>(inMain_.data(), loop.sensors));
  frame.inView = voted.anyTracked();
  if (frame.inView) loop.session.personSeenUs = frame.nowUs;
  toBodyFrame(voted, c.bodyFrame, user_);
  frame.voted = &voted;
  frame.user = &user_;
}

}  // namespace tandem::loop
