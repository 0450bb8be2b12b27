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
  if (tracker_) return tracker_->track(frame.depth.view(), gravity);
  return frame.skeleton;
}

void TrackingStage::reset() noexcept {
  if (tracker_) tracker_->reset();
}

}  // namespace tandem::loop
