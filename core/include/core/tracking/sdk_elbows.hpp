#pragma once
// Where the Kinect SDK puts the elbow along the arm, against the body model's (sdk_joints.hpp
// places the shoulders and moves the wrist): the SDK's elbow lies further down the arm, its upper
// arm the larger share of shoulder to wrist. Over UTD-MHAD's SDK skeletons that share is 0.533 to
// 0.542 for every person and either arm (the model's, fitted to the same depth: 0.485 to 0.493);
// UTKinect-Action3D's and NW-UCLA's SDK skeletons give 0.52 and 0.51.

#include <array>

#include "core/skeleton.hpp"

namespace tandem::tracking {

// The SDK's upper arm as a share of shoulder to wrist (UTD-MHAD subjects 1-2: 0.535-0.538).
inline constexpr float kSdkUpperArmShare = 0.536f;

// The elbows of joints already in the SDK's definition otherwise (sdkJoints()) moved along the
// upper arm to kSdkUpperArmShare of the arm's length (shoulder to elbow to wrist) from the
// shoulder: the same point of the bone on a straight arm or a bent one.
void placeElbowsAsTheSdk(std::array<Vec3, kJointCount>& joint) noexcept;

}  // namespace tandem::tracking
