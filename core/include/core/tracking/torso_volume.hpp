#pragma once
// A limb's joint fitted inside the torso, on the far side of its midline (the right elbow in the
// left half of the chest): no arm or leg lies there, so the fit has laid the limb onto the torso's
// surface, which then agrees with the depth as well as the torso itself does. The sensor does not
// see that joint (SPEC §4: a guessed joint is never reported Tracked). The torso is the model's
// elliptic cylinder (body_model.hpp, with BodyModel::torsoLean's forward lean). Likewise a limb's
// joint inside the head's sphere.
// \context Pure functions; they allocate nothing.

#include "core/skeleton.hpp"
#include "core/tracking/body_model.hpp"
#include "core/tracking/model_fit.hpp"

namespace tandem::tracking {

// +1 for the joints of the left arm and leg past their root, -1 for the right's, 0 for the trunk's
// and the head (the shoulders and hips belong to the torso).
constexpr float limbSide(Joint j) {
  switch (j) {
    case Joint::ElbowLeft:
    case Joint::WristLeft:
    case Joint::HandLeft:
    case Joint::KneeLeft:
    case Joint::AnkleLeft:
    case Joint::FootLeft:
      return 1.0f;
    case Joint::ElbowRight:
    case Joint::WristRight:
    case Joint::HandRight:
    case Joint::KneeRight:
    case Joint::AnkleRight:
    case Joint::FootRight:
      return -1.0f;
    default:
      return 0.0f;
  }
}

// An elbow counts from where its own surface (the upper arm's radius) touches the torso: an elbow
// past the midline lies there only with the upper arm drawn across the body, which brings it
// forward, away from the chest. A wrist, a hand or a leg's joint counts from its centre inside
// (crossed arms rest the hands on the chest's other half).
inline bool insideTorsoPastMidline(const BodyPose& pose, const BodyModel& m, Joint joint) {
  const float side = limbSide(joint);
  if (side == 0) return false;
  const float reach =
      joint == Joint::ElbowLeft || joint == Joint::ElbowRight ? m.upperArmRadius : 0.0f;
  const Vec3 q =
      pose.joint[index(joint)] - (pose.joint[index(Joint::HipCenter)] - pose.up * m.hipDrop);
  const float along = q.dot(pose.up);
  if (along < 0 || along > m.partLength(Part::Torso)) return false;
  const float l = q.dot(pose.left), f = q.dot(pose.fwd) - m.torsoLean * along;
  const float el = l / (m.torsoHalfWidth + reach), ef = f / (m.torsoHalfDepth + reach);
  return side * l < 0 && el * el + ef * ef < 1.0f;
}

// A limb's joint fitted inside the head (the model's sphere): the fit has folded the arm up onto
// the head, whose surface then agrees with the depth; no limb lies there, so the sensor does not
// see that joint. The elbow counts from where its own surface touches the head, as at the torso.
inline bool insideHead(const BodyPose& pose, const BodyModel& m, Joint joint) {
  if (limbSide(joint) == 0) return false;
  const float reach =
      joint == Joint::ElbowLeft || joint == Joint::ElbowRight ? m.upperArmRadius : 0.0f;
  const float r = m.head + reach;
  return (pose.joint[index(joint)] - pose.joint[index(Joint::Head)]).squaredNorm() < r * r;
}

}  // namespace tandem::tracking
