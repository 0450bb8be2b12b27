#include "core/tracking/folded_leg.hpp"

namespace tandem::tracking {

namespace {

std::size_t hipOf(std::size_t leg) {
  return index(leg == 0 ? Joint::HipLeft : Joint::HipRight);
}

}  // namespace

std::array<bool, 2> legsFoldedUp(const std::array<Vec3, kJointCount>& joint, const Vec3& up,
                                 float overM) noexcept {
  std::array<bool, 2> folded{};
  for (std::size_t leg = 0; leg < 2; ++leg) {
    const std::size_t hip = hipOf(leg);
    folded[leg] = up.dot(joint[hip + 2] - joint[hip]) > overM;  // the ankle over the hip
  }
  return folded;
}

bool kneeRaisedStanding(const std::array<Vec3, kJointCount>& joint, const BodyAxes& axes,
                        float soles, const BodyModel& model, std::size_t leg) noexcept {
  const std::size_t hip = hipOf(leg);
  const float legLength = model.thigh + model.shin + 2.0f * model.footRadius;
  return axes.forward.dot(joint[hip + 1] - joint[hip]) > kRaisedKneeAhead * model.thigh &&
         axes.up.dot(joint[hip]) - soles > kBentLegShare * legLength;
}

void hangLeg(BodyPose& pose, const BodyModel& model, std::size_t leg) noexcept {
  const std::size_t hip = hipOf(leg), knee = hip + 1, ankle = hip + 2, foot = hip + 3;
  pose.localDir[knee] = pose.localDir[ankle] = Vec3(0, -1, 0);
  pose.joint[knee] = pose.joint[hip] - pose.up * model.thigh;
  pose.joint[ankle] = pose.joint[knee] - pose.up * model.shin;
  pose.joint[foot] =
      pose.joint[ankle] + (pose.fwd * 0.966f - pose.up * 0.259f).normalized() * model.foot;
}

}  // namespace tandem::tracking
