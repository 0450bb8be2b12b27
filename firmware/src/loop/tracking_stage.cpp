#include "loop/tracking_stage.hpp"

namespace tandem::loop {

Result<TrackingStage> TrackingStage::create(const FrameSource& source) {
  TrackingStage stage;
  stage.level_ = source.level();
  if (source.level() == SourceLevel::Depth) {
    tracking::TrackerConfig config;
    config.intrinsics = source.intrinsics();
    auto tracker = tracking::BodyTracker::create(config);
    if (!tracker) {
      return fail(tracker.error().code,
                  "sensor '" + source.info().bus + "': body tracking: " + tracker.error().message);
    }
    stage.tracker_.emplace(std::move(*tracker));
  }
  return stage;
}

const Skeleton& TrackingStage::skeletonOf(const SensorFrame& frame,
                                          const std::optional<Vec3>& gravity) noexcept {
  out_ = tracker_ ? tracker_->track(frame.depth.view(), gravity) : frame.skeleton;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (out_.position[j].allFinite()) continue;
    out_.position[j] = Vec3::Zero();
    out_.state[j] = TrackingState::NotTracked;
    ++nonFinite_;
  }
  return out_;
}

void TrackingStage::reset() noexcept {
  if (tracker_) tracker_->reset();
}

}  // namespace tandem::loop
