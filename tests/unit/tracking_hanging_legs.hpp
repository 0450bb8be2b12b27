#pragma once
// Legs for the legs' tracking tests, in the camera frame (x to the person's left facing the
// sensor, y down, z away from the sensor): a standing fit's legs, hanging straight down.

#include <array>
#include <cstddef>
#include <utility>

#include "core/joints.hpp"
#include "core/tracking/body_model.hpp"

namespace tandem::tracking::test {

// Both legs hanging straight down from hips 9 cm either side of the body's centre at height 0
// (y = 0) and depth hipZ, the feet `foot` long pointing at the sensor.
inline void hangBothLegs(std::array<Vec3, kJointCount>& joint, const BodyModel& model, float hipZ,
                         float foot) {
  for (const auto& [hip, x] :
       {std::pair{Joint::HipLeft, 0.09f}, std::pair{Joint::HipRight, -0.09f}}) {
    const std::size_t h = index(hip);  // then its knee, ankle and foot
    joint[h] = Vec3(x, 0, hipZ);
    joint[h + 1] = Vec3(x, model.thigh, hipZ);
    joint[h + 2] = Vec3(x, model.thigh + model.shin, hipZ);
    joint[h + 3] = Vec3(x, model.thigh + model.shin, hipZ - foot);
  }
}

}  // namespace tandem::tracking::test
