// A limb's joint inside the torso past its midline (core/tracking/torso_volume.hpp): the right
// elbow laid onto the left half of the chest is caught; an elbow at its own side or behind the
// torso, a hand in front of the chest across the midline, a joint inside the torso's own half, the
// legs under it and the head and hands above it are not. A limb's joint inside the head (an arm
// folded up onto it) is caught; a hand on the head's surface, an elbow beside it, are not.

#include <gtest/gtest.h>

#include "core/tracking/torso_volume.hpp"

namespace tandem::tracking {
namespace {

struct StandingPose {
  BodyModel m = bodyModelForStature(1.76f);
  BodyPose pose;
  Vec3 hc = Vec3(0, 0, 3.0f);
  StandingPose() {
    pose.up = Vec3(0, -1, 0);  // camera frame, facing the sensor
    pose.left = Vec3(1, 0, 0);
    pose.fwd = pose.left.cross(pose.up);
    pose.joint.fill(hc);
  }
  // A point of the body frame (left, up above the hip centre, forward), fractions of the
  // torso's half-width and half-depth.
  Vec3 at(float l, float upM, float f) const {
    return hc + pose.left * (l * m.torsoHalfWidth) + pose.up * upM +
           pose.fwd * (f * m.torsoHalfDepth + m.torsoLean * (upM + m.hipDrop));
  }
  bool inside(Joint j, const Vec3& p) {
    pose.joint[index(j)] = p;
    return insideTorsoPastMidline(pose, m, j);
  }
  // The head's joint where a standing person's is (returned), for insideHead().
  Vec3 placeHead() {
    const Vec3 head = at(0.0f, 0.75f, 0.0f);
    pose.joint[index(Joint::Head)] = head;
    return head;
  }
  bool insideTheHead(Joint j, const Vec3& p) {
    pose.joint[index(j)] = p;
    return insideHead(pose, m, j);
  }
};

TEST(TorsoVolume, ARightElbowLaidOntoTheLeftHalfOfTheChestIsCaught) {
  StandingPose s;
  EXPECT_TRUE(s.inside(Joint::ElbowRight, s.at(0.8f, 0.40f, 0.3f)));
  EXPECT_TRUE(s.inside(Joint::WristRight, s.at(0.3f, 0.25f, -0.5f)));
  EXPECT_TRUE(s.inside(Joint::ElbowLeft, s.at(-0.6f, 0.30f, 0.0f)));  // mirrored
  // An elbow's own surface on the chest's far half (its centre just outside the torso); a wrist
  // there is not caught (crossed arms rest on the chest).
  EXPECT_TRUE(s.inside(Joint::ElbowRight, s.at(0.9f, 0.40f, 0.8f)));
  EXPECT_FALSE(s.inside(Joint::WristRight, s.at(0.9f, 0.40f, 0.8f)));
}

TEST(TorsoVolume, JointsWhereALimbCanLieAreNot) {
  StandingPose s;
  // Hanging at its own side, just outside the torso; pulled back behind it (a horse stance).
  EXPECT_FALSE(s.inside(Joint::ElbowRight, s.at(-1.2f, 0.25f, 0.0f)));
  EXPECT_FALSE(s.inside(Joint::ElbowRight, s.at(-1.0f, 0.20f, -1.3f)));
  // Arms crossed: the right hand in front of the chest's left half.
  EXPECT_FALSE(s.inside(Joint::HandRight, s.at(0.6f, 0.35f, 1.5f)));
  // Inside the torso's own half (a fit error, not a limb on the wrong side): left to the depth.
  EXPECT_FALSE(s.inside(Joint::ElbowRight, s.at(-0.5f, 0.30f, 0.0f)));
  // Under the torso: a knee crossing the midline (legs crossed) is no torso point.
  EXPECT_FALSE(s.inside(Joint::KneeRight, s.at(0.3f, -0.30f, 0.0f)));
  // Above it: the head, and a hand raised over the shoulders.
  EXPECT_FALSE(s.inside(Joint::Head, s.at(0.0f, 0.75f, 0.0f)));
  EXPECT_FALSE(s.inside(Joint::HandRight, s.at(0.5f, 0.80f, 0.0f)));
  // The trunk's own joints lie inside it.
  EXPECT_FALSE(s.inside(Joint::Spine, s.at(0.0f, 0.2f, 0.0f)));
  EXPECT_FALSE(s.inside(Joint::ShoulderRight, s.at(0.1f, 0.5f, 0.0f)));
}

TEST(HeadVolume, AnArmFoldedOntoTheHeadIsCaught) {
  StandingPose s;
  const Vec3 head = s.placeHead();
  auto inside = [&](Joint j, const Vec3& p) { return s.insideTheHead(j, p); };
  // A wrist at the head's centre, a hand half a radius in front of it.
  EXPECT_TRUE(inside(Joint::WristRight, head));
  EXPECT_TRUE(inside(Joint::HandLeft, head + s.pose.fwd * (0.5f * s.m.head)));
  // An elbow whose own surface reaches into the head.
  EXPECT_TRUE(
      inside(Joint::ElbowRight, head - s.pose.left * (s.m.head + 0.5f * s.m.upperArmRadius)));
}

TEST(HeadVolume, LimbsAtTheHeadButOutsideItAreNot) {
  StandingPose s;
  const Vec3 head = s.placeHead();
  auto inside = [&](Joint j, const Vec3& p) { return s.insideTheHead(j, p); };
  // A hand resting on the top of the head (its centre a hand's thickness above the skull).
  EXPECT_FALSE(inside(Joint::HandRight, head + s.pose.up * (s.m.head + 0.03f)));
  // An elbow raised beside the head (a press at its top), its surface clear of the head.
  EXPECT_FALSE(
      inside(Joint::ElbowLeft, head + s.pose.left * (s.m.head + 1.5f * s.m.upperArmRadius)));
  // The trunk's joints and the head itself are not limbs.
  EXPECT_FALSE(inside(Joint::ShoulderCenter, head));
  EXPECT_FALSE(inside(Joint::Head, head));
}

}  // namespace
}  // namespace tandem::tracking
