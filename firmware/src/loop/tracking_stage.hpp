#pragma once
// Depth to skeleton, one per sensor (SPEC §1 step 2, §4): the only place the loop meets body
// tracking. A skeleton-level source passes its skeleton through; a depth-level source needs the
// body tracker (tandem::tracking::BodyTracker, core/tracking), which this build does not have yet,
// so create() refuses it with the reason. When the tracker lands: hold a
// std::optional<tracking::BodyTracker>, make it in create() from
// TrackerConfig{source.intrinsics()}, and return tracker_->track(frame.depth.view(), gravity)
// from skeletonOf().
// Budget (SPEC §11): pass-through is a copy; the tracker's own budget is under 5 ms per frame.
// \context create() at configure; skeletonOf() from the loop (no allocation).

#include <optional>

#include "loop/frame_source.hpp"

namespace tandem::loop {

class TrackingStage {
 public:
  static Result<TrackingStage> create(const FrameSource& source);

  const Skeleton& skeletonOf(const SensorFrame& frame, const std::optional<Vec3>& gravity) noexcept;

 private:
  TrackingStage() = default;
  SourceLevel level_ = SourceLevel::Skeleton;
};

}  // namespace tandem::loop
