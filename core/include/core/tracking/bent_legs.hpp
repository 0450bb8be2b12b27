#pragma once
// A bent leg's knee and ankle found on the depth. A seated or squatting person's thighs point at
// the sensor: seen end-on they are a few points in front of the hips, and the fit (thighs and
// shins of the model's lengths, from legs hanging straight down) draws the knees 30 cm under the
// SDK's, the ankles under the hips (UTD-MHAD's sit to stand, doc/tuning.md). The depth shows the
// bend directly: the knee is the leg's foremost surface above its shin, ahead of the hip, and
// the shin hangs from it to the soles. The SDK's knee there lies at that front, a thigh's radius
// behind it (its thigh shortens from 0.38-0.48 m standing to 0.23-0.32 m seated or squatting,
// UTD-MHAD subjects 1-2): the knees and ankles reported as the SDK's are taken from the depth so,
// the body model's fit left as it is.

#include <array>
#include <cstdint>
#include <span>

#include "core/skeleton.hpp"
#include "core/tracking/body_model.hpp"

namespace tandem::tracking {

// The person's axes (unit vectors).
struct BodyAxes {
  Vec3 left, up, forward;  // forward: left x up, towards the sensor
};

// A bent leg: its hip less than this share of the leg's length (thigh, shin and the SDK's ankle
// height) above the soles (UTD-MHAD: 0.97-1.0 standing, about half seated or squatting)...
inline constexpr float kBentLegShare = 0.75f;
// ... and its knee this far ahead of its hip (m, along forward): standing, the leg's foremost
// point lies 0.13-0.17 m ahead of the SDK's hip joint (subject 1), seated 0.2-0.4 m.
inline constexpr float kBentKneeAheadM = 0.15f;
// The knee is looked for from this share of the thigh's length under the hip (the shin below it
// is not the knee) to a thigh's breadth over it (a low seat's knees rise over the hips).
inline constexpr float kKneeUnderHip = 0.6f;

// In `joint` (the SDK's definition, sdk_joints.hpp), each bent leg: the knee a thigh's radius
// behind the leg's foremost person point (along its view ray) in the knee's band, the ankle at
// the SDK's ankle height above the person's lowest point (`soles`, along up), a shin's radius
// behind the lower shin's front (the points 5-20 cm over the ankle) or under the knee where none
// is found, the foot forwards and 15 degrees down from the ankle. The points to the hip's side of
// the midline between the hips belong to its leg, unless the fit gave them to an arm (`parts`,
// per point: a hand held in front of the knees). Returns how many legs were placed.
int placeBentLegs(std::span<const Vec3> points, std::span<const std::int8_t> parts,
                  const BodyAxes& axes, float soles, const BodyModel& model,
                  std::array<Vec3, kJointCount>& joint) noexcept;

}  // namespace tandem::tracking
