// A knee raised towards the sensor (marching: the thigh level, pointing at the camera, the shin
// hanging from the knee): the thigh is seen end-on, as the knee's front, and the foot points at the
// sensor too. The tracker places that leg's knee, ankle and foot within 10 cm of the truth while
// the knee is up, for people of different sizes, either leg, facing the sensor or turned from it. A
// foot fitted pointing backwards from the ankle (the heel's way, within the ankle's range against
// the shin but behind it) was 33 cm off for the taller person.

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include "tracking_scene.hpp"

namespace tandem::tracking {
namespace {

using namespace test;

// Standing for half a second, the knee raised over the next half second (a marching step's pace)
// and held up, the thigh level at the top.
LegPose raisedLeg(double t) {
  const auto k = static_cast<float>(std::clamp((t - 0.5) / 0.5, 0.0, 1.0));
  return LegPose{0, 0.41f * k, 0.43f * k, 0, 8};
}
PoseParams rightKneeUp(double t) {
  PoseParams p;
  p.legR = raisedLeg(t);
  return p;
}
PoseParams leftKneeUp(double t) {
  PoseParams p;
  p.legL = raisedLeg(t);
  return p;
}

struct LegJoints {
  std::array<Joint, 3> joints;  // knee, ankle, foot
};

TEST(RaisedKnee, TheLegRaisedTowardsTheSensorIsPlacedWithinTenCentimetres) {
  const std::array<std::pair<PoseOverTime::PoseAt, LegJoints>, 2> legs = {{
      {&rightKneeUp, {{Joint::KneeRight, Joint::AnkleRight, Joint::FootRight}}},
      {&leftKneeUp, {{Joint::KneeLeft, Joint::AnkleLeft, Joint::FootLeft}}},
  }};
  for (const auto& [pose, leg] : legs) {
    for (const float facing : {0.0f, 30.0f, -40.0f}) {
      for (const BodyShape shape : {BodyShape{1.60f, 0.9f}, BodyShape{1.85f, 1.15f}}) {
        Scene scene(std::make_shared<PoseOverTime>(pose, shape), sensorAt(facing));
        BodyTracker tracker = makeTracker();
        // The frames with the knee up (from 1.1 s: the leg at its top, the fit given a few frames).
        std::array<double, 3> sum{};
        int n = 0;
        for (std::uint64_t k = 0; k < 60; ++k) {
          const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
          if (k < 33) continue;
          const auto& truth = scene.sensor->truth().sensor;
          for (std::size_t i = 0; i < 3; ++i) {
            const std::size_t j = index(leg.joints[i]);
            sum[i] += static_cast<double>((s.position[j] - truth[j]).norm());
          }
          ++n;
        }
        for (std::size_t i = 0; i < 3; ++i)
          EXPECT_LT(sum[i] / n, 0.10)
              << jointName(index(leg.joints[i])) << " mean error (m), stature " << shape.stature
              << ", the sensor " << facing << " degrees";
      }
    }
  }
}

// The torso does not turn with the raised thigh. The pelvis's left-right line taken from the two
// thighs' points' centres moved the rising thigh's side forward by half its rise, and the torso
// turned with it: here the shoulders' line 37-43 degrees round, a shoulder 14-17 cm off (the
// virtual marching: 45 degrees, 18 cm). While the knee rises and is held up, the shoulders' line
// stays within 20 degrees of the truth's and each shoulder within 10 cm (13-17 degrees and 4-8 cm
// from the thighs' axes at the hips: held up for a second, the turn the thighs no longer show
// stays).
TEST(RaisedKnee, TheTorsoDoesNotTurnWithTheRaisedThigh) {
  const auto yawOf = [](const std::array<Vec3, kJointCount>& joint) {
    const Vec3 lr = joint[index(Joint::ShoulderLeft)] - joint[index(Joint::ShoulderRight)];
    return Vec3(lr.x(), 0, lr.z()).normalized();
  };
  for (const PoseOverTime::PoseAt pose : {&rightKneeUp, &leftKneeUp}) {
    for (const float facing : {0.0f, 30.0f}) {
      const BodyShape shape{1.74f, 1.0f};
      Scene scene(std::make_shared<PoseOverTime>(pose, shape), sensorAt(facing));
      BodyTracker tracker = makeTracker();
      float worstTurn = 0, worstShoulder = 0;
      for (std::uint64_t k = 0; k < 60; ++k) {
        const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
        if (k < 15) continue;
        const auto& truth = scene.sensor->truth().sensor;
        worstTurn = std::max(
            worstTurn, std::acos(std::min(1.0f, yawOf(s.position).dot(yawOf(truth)))) * 57.2958f);
        for (const Joint j : {Joint::ShoulderLeft, Joint::ShoulderRight})
          worstShoulder = std::max(worstShoulder, (s.position[index(j)] - truth[index(j)]).norm());
      }
      EXPECT_LT(worstTurn, 20.0f) << "the sensor " << facing << " degrees";
      EXPECT_LT(worstShoulder, 0.10f) << "the sensor " << facing << " degrees";
    }
  }
}

}  // namespace
}  // namespace tandem::tracking
