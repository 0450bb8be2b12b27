// A person seated and still, facing the sensor (the first second of UTD-MHAD's sit to stand): the
// thighs point at the sensor, the shins hang to the floor, and the fit is lost and the person
// placed afresh frame after frame. The fresh placement took the person's turn from what it found
// where the shins of a standing person of the model's stature would be; under a seated person's
// head that lies under the floor, and it took the feet, near and far along the view ray, for the
// two shins side by side: the torso came out turned 50-60 degrees, one way or the other, frame by
// frame (here the taller person 96 degrees). The shoulders' line stays within 20 degrees of the
// truth's.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "tracking_scene.hpp"

namespace tandem::tracking {
namespace {

using namespace test;

// Seated on a chair the sensor does not see: the pelvis lowered and back, the feet on the floor in
// front of it, the knees bent towards the sensor.
PoseParams seated(double) {
  PoseParams p;
  p.drop = 0.45f;
  p.shiftZ = -0.30f;
  p.legL.fwd = p.legR.fwd = 0.05f;
  return p;
}

Vec3 shouldersLine(const std::array<Vec3, kJointCount>& joint) {
  const Vec3 lr = joint[index(Joint::ShoulderLeft)] - joint[index(Joint::ShoulderRight)];
  return Vec3(lr.x(), 0, lr.z()).normalized();
}

TEST(Seated, ASeatedPersonPlacedAfreshFacesTheSensorAsTheyDo) {
  for (const BodyShape shape : {BodyShape{1.60f, 0.9f}, BodyShape{1.85f, 1.15f}}) {
    Scene scene(std::make_shared<PoseOverTime>(&seated, shape), sensorAt(0));
    BodyTracker tracker = makeTracker();
    float worstTurn = 0;
    for (std::uint64_t k = 0; k < 30; ++k) {
      const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
      const float cos = shouldersLine(s.position).dot(shouldersLine(scene.sensor->truth().sensor));
      worstTurn = std::max(worstTurn, std::acos(std::min(1.0f, cos)) * 57.2958f);
    }
    EXPECT_LT(worstTurn, 20.0f) << "stature " << shape.stature;
  }
}

}  // namespace
}  // namespace tandem::tracking
