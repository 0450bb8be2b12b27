#include "loop/tracking_stage.hpp"

namespace tandem::loop {

Result<TrackingStage> TrackingStage::create(const FrameSource& source) {
  TrackingStage stage;
  stage.level_ = source.level();
  if (source.level() == SourceLevel::Depth) {
    return fail(ErrorCode::Unsupported,
                "sensor '" + source.info().bus + "' (" + source.info().model +
                    ") gives depth frames, and this build has no body tracker to turn them into "
                    "skeletons yet; use skeleton-level sources (the virtual Kinect's skeleton mode "
                    "or a replayed skeleton recording)");
  }
  return stage;
}

const Skeleton& TrackingStage::skeletonOf(const SensorFrame& frame,
                                          const std::optional<Vec3>&) noexcept {
  return frame.skeleton;
}

}  // namespace tandem::loop
