#pragma once
// A leg folded up over its hip. A thigh seen end-on (a lunge's front leg, a bowler's step towards
// the sensor) can take the torso's or the other leg's points and rise across the body, its shin
// folding up after it: on UTD-MHAD's lunges the fitted ankle rose 0.4-0.6 m over the hip and
// stayed there to the sequence's end, the person long upright again, the torso's fit turned with
// it (doc/tuning.md). No standing, stepping, seated or squatting person's ankle lies over their
// hip, and the fit does not bring such a leg back down: the person is placed afresh.
// Not while the other knee is raised towards the sensor, the person standing on the folded leg
// (marching, a knee lifted level): there the fitted standing leg can fold up across the raised
// thigh too, and a fresh placement (the turn from two shins, the legs hanging) hangs the raised
// leg (50-62 cm off in the RaisedKnee test); the folded leg alone is hung from its hip, the rest of
// the fit kept.

#include <array>
#include <cstddef>

#include "core/skeleton.hpp"
#include "core/tracking/bent_legs.hpp"
#include "core/tracking/body_model.hpp"
#include "core/tracking/model_fit.hpp"

namespace tandem::tracking {

// A raised thigh's knee lies this share of the thigh's length ahead of its hip, or more (the knee
// lifted 30 degrees or more from hanging; standing, the model's knee lies under its hip).
inline constexpr float kRaisedKneeAhead = 0.5f;

// Per leg (0 left, 1 right) of `joint` (the model's joints): whether its ankle lies more than
// `overM` over its hip along `up` (unit).
std::array<bool, 2> legsFoldedUp(const std::array<Vec3, kJointCount>& joint, const Vec3& up,
                                 float overM) noexcept;

// Whether the leg's (0 left, 1 right) thigh is raised towards the sensor with the person standing:
// its knee kRaisedKneeAhead of a thigh or more ahead of its hip, the hip more than kBentLegShare of
// the leg's length (thigh, shin and the ankle's height) over `soles`, the person's lowest point
// along axes.up (a seated or squatting person's knees lie ahead too, their hips low).
bool kneeRaisedStanding(const std::array<Vec3, kJointCount>& joint, const BodyAxes& axes,
                        float soles, const BodyModel& model, std::size_t leg) noexcept;

// The leg (0 left, 1 right) of `pose` hung straight down from its hip along the torso's down, the
// foot forwards and 15 degrees down, as a new person's legs are placed (limb_search.cpp).
void hangLeg(BodyPose& pose, const BodyModel& model, std::size_t leg) noexcept;

}  // namespace tandem::tracking
