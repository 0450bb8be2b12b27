#pragma once
// Where the Kinect SDK puts its joints, against the body model's own (body_model.hpp: Winter's
// joint centres, the virtual Kinect's truth). The SDK's skeletons of standing people (UTD-MHAD,
// UTKinect-Action3D and NW-UCLA agree within a few thousandths of the stature) place the
// shoulders lower under ShoulderCenter (0.064 H against the model's 0.012 H), Spine higher above
// HipCenter's, the hand joint nearer the wrist (0.037 H against 0.054 H) and the foot joint
// nearer the ankle (0.047 H against 0.091 H); its ankle lies higher and nearer the front of the
// leg than the shin's axis (0.018 H each). The torso's joints and the ankles are moved by their
// offset in the person's body frame (left, up, forward to the sensor; fractions of the stature H,
// left and right mirror images), the wrist and the foot along their limb. Offsets: the median over the first ten frames of the arm actions of UTD-MHAD
// subjects 1 and 2 (model joint minus the SDK's), with the whole skeleton's sideways shift left
// out (a shift of every joint is the recording's registration of depth and skeleton, not where a
// joint lies); the ankles' over the first ten frames of every action of subjects 1 and 2 (the
// people stand there), its sideways part left out (the two sides disagree on it). The knees' and
// the feet's medians there (0.01-0.014 H) were tried and left out: on subjects 3 and 4 they
// moved those joints away from the SDK's (doc/tuning.md).

#include <array>

#include "core/skeleton.hpp"
#include "core/tracking/body_model.hpp"

namespace tandem::tracking {

enum class JointDefinition : std::uint8_t {
  KinectSdk,  // as the Kinect SDK reports them (recordings, the real reference skeletons)
  Model,      // the body model's joint centres (as the virtual Kinect's truth places them)
};

struct SdkOffset {
  float outward, up, forward;  // model minus SDK, fractions of the stature; outward: to its side
};

// Per joint (the model's minus the SDK's); zero for the joints moved along their limb or left as
// fitted.
inline constexpr std::array<SdkOffset, kJointCount> kSdkOffset = {{
    {0.0f, -0.035f, 0.016f},     // HipCenter
    {0.0f, 0.023f, 0.037f},      // Spine
    {0.0f, -0.021f, -0.007f},    // ShoulderCenter
    {0.0f, -0.038f, 0.002f},     // Head
    {0.0045f, 0.0366f, 0.0006f}, // ShoulderLeft
    {},
    {},
    {},
    {0.0045f, 0.0366f, 0.0006f}, // ShoulderRight
    {},
    {},
    {},
    {0.0075f, -0.0207f, 0.0184f}, // HipLeft
    {},
    {0.0f, -0.0182f, -0.0175f},   // AnkleLeft
    {},
    {0.0075f, -0.0207f, 0.0184f}, // HipRight
    {},
    {0.0f, -0.0182f, -0.0175f},   // AnkleRight
    {},
}};

// The SDK's wrist-to-hand and ankle-to-foot lengths (fractions of H, the three recordings'
// medians, UTD-MHAD subjects 1-2 chosen) against the model's.
inline constexpr float kSdkHandLength = 0.037f;
inline constexpr float kSdkFootLength = 0.047f;

// The model's joints (camera frame, the torso's axes left, up, forward) as the SDK places them.
std::array<Vec3, kJointCount> sdkJoints(const std::array<Vec3, kJointCount>& joint,
                                        const BodyModel& model, const Vec3& left, const Vec3& up,
                                        const Vec3& forward);

}  // namespace tandem::tracking
