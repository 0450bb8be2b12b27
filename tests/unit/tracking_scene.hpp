#pragma once
// Scenes for the body-tracking tests: a virtual person (or nobody) seen by one virtual Kinect.

#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "core/tracking/body_tracker.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::tracking::test {

using namespace tandem::virt;

// A person whose pose is a function of time.
class PoseOverTime final : public MotionSource {
 public:
  using PoseAt = PoseParams (*)(double seconds);
  PoseOverTime(PoseAt f, const BodyShape& shape)
      : f_(f), shape_(shape), dims_(dimensionsFor(shape)) {}
  std::array<Vec3, kJointCount> jointsAt(double t) const noexcept override {
    return poseJoints(f_(t), dims_);
  }
  const BodyShape& shape() const noexcept override { return shape_; }

 private:
  PoseAt f_;
  BodyShape shape_;
  BodyDimensions dims_;
};

inline PoseParams standing(double) {
  return PoseParams{};
}

// Arms held out to the sides with the forearms up (the "goal post" of the vertical press).
inline PoseParams goalPost(double) {
  PoseParams p;
  p.armL = p.armR = ArmPose{10, 88, 90, 95};
  return p;
}

inline Placement sensorAt(float azimuthDeg) {
  const float a = azimuthDeg * 3.14159265f / 180.0f;
  Placement p;
  p.name = "test";
  p.position = Vec3(3.1f * std::sin(a), 1.0f, 3.1f * std::cos(a));
  p.yawDeg = azimuthDeg;
  return p;
}

// One sensor watching one motion; frame k rendered on demand.
struct Scene {
  ManualClock clock;
  std::shared_ptr<const MotionSource> motion;
  std::unique_ptr<VirtualRoom> room;
  std::unique_ptr<VirtualKinect> sensor;

  Scene(std::shared_ptr<const MotionSource> m, const Placement& placement, std::uint64_t seed = 5)
      : motion(std::move(m)) {
    room = std::make_unique<VirtualRoom>(motion, clock);
    VirtualKinectOptions o;
    o.placement = placement;
    o.seed = seed;
    sensor = std::make_unique<VirtualKinect>(*room, o);
  }
  DepthFrameView frame(std::uint64_t k) {
    sensor->renderFrame(k);
    return {sensor->renderer().millimetres(), sensor->intrinsics(), sensor->truth().timestampUs,
            static_cast<std::uint32_t>(k)};
  }
};

// The room without anybody: floor and back wall as a sensor sees them (camera frame).
struct EmptyRoom {
  DepthRenderer renderer;
  BodySurface nobody;
  SceneBackground background;
  explicit EmptyRoom(const Placement& placement, std::uint64_t seed = 9) {
    renderer.configure(kinectV1Intrinsics(), SensorImperfections{}, seed);
    RigidTransform toCamera = roomToSensor(placement);
    toCamera.rotation.row(0) *= -1.0f;
    toCamera.rotation.row(1) *= -1.0f;
    toCamera.translation.x() *= -1.0f;
    toCamera.translation.y() *= -1.0f;
    background = roomBackground(toCamera);
  }
  DepthFrameView frame(std::uint64_t k) {
    renderer.render(nobody, background, k);
    return {renderer.millimetres(), renderer.intrinsics(),
            static_cast<std::int64_t>(k) * kFramePeriodUs, static_cast<std::uint32_t>(k)};
  }
};

inline BodyTracker makeTracker(const Intrinsics& in = kinectV1Intrinsics()) {
  TrackerConfig c;
  c.intrinsics = in;
  c.joints = JointDefinition::Model;  // as the virtual Kinect's truth places them
  return std::move(*BodyTracker::create(c));
}

}  // namespace tandem::tracking::test
