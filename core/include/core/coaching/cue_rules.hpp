#pragma once
// What a coach says about a limb that is off (SPEC §7.2): its error against the expert's frame at
// the same moment of the routine (the warping path's match), in the body frame, turned into a
// short imperative with the limb's side ("Lift your left knee higher", "Keep your upper arms at
// your sides", "Keep your back straight").
//
// The body frame (core/body_frame.hpp): x towards the person's right, y up, z = x cross y, which
// points behind the person (forward is -z).
//
// Three steps, each a pure function:
//  - limbError(): per limb, the difference of the user's and the expert's limb directions (unit
//    vectors, so a chord: 0.35 is 20 degrees) and the bend of the joint at its far end (elbow,
//    knee) against the expert's;
//  - limbToName(): the limb a coach names for the limb that scored worst. The hand of a swinging
//    arm is off the most, but the fault is the upper arm's: walking up the limb's chain (hand,
//    forearm, upper arm), the most proximal limb whose own error is at least half the worst's is
//    named; a hand or foot is named by its forearm or shin (an 8 cm hand's direction is mostly
//    noise, and a coach speaks of arms and legs), and the neck by the upper back where the back
//    leans the same way by at least kMinNamedDegrees, or both back segments by half of it each
//    (the head is carried by the back);
//  - errorKind() and wordCue(): the direction of the error that dominates, and its words.
// \context any thread; no allocation.

#include <array>
#include <span>
#include <string_view>

#include "core/coaching/cue.hpp"
#include "core/skeleton.hpp"

namespace tandem::coaching {

struct LimbError {
  Vec3 offset = Vec3::Zero();  // user's limb direction minus the expert's, body frame
  float degrees = 0;           // the angle between the two directions
  float bendDegrees = 0;       // flexion at the far joint (elbow, knee), user minus expert
};
using LimbErrors = std::array<LimbError, kLimbCount>;

void limbErrors(const Skeleton& user, const Skeleton& expert, LimbErrors& out) noexcept;

// The body parts a coach speaks of; a limb's part, side and mirror image.
enum class BodyPart : std::uint8_t { Back, Head, Shoulder, UpperArm, Forearm, Hips, Thigh, Shin };
enum class Side : std::uint8_t { Centre, Left, Right };
BodyPart bodyPartOf(std::size_t limb) noexcept;
Side sideOf(std::size_t limb) noexcept;
std::size_t mirrorLimb(std::size_t limb) noexcept;  // the centre limbs are their own

// A named limb's error must be at least this large: below it, the limb is as the expert's
// within the spread of correct people (the grading's dead zones, SPEC §7.1, are smaller than
// this in every limb, so a limb the grading calls off and that passes it is off by eye too).
inline constexpr float kMinNamedDegrees = 12.0f;
// A bend (elbow, knee) this much away from the expert's, and most of the limb's error, is told as
// bent or straight rather than as a direction.
inline constexpr float kBendDegrees = 20.0f;

// unnamed (optional): limbs the walk up the chain passes over (the coach's: within the tracker's
// floor, where the error is as much the tracker's as the person's).
using LimbFlags = std::array<bool, kLimbCount>;
std::size_t limbToName(const LimbErrors& errors, std::size_t worst,
                       const LimbFlags* unnamed = nullptr) noexcept;

// The top of the limb's arm, leg or trunk chain as limbToName() walks it (the upper arm of an
// arm, the thigh of a leg, the lower back of the trunk; a collarbone or a hip is its own), and
// whether upper lies above lower in one chain (a limb is not above itself).
std::size_t chainTop(std::size_t limb) noexcept;
bool chainAbove(std::size_t upper, std::size_t lower) noexcept;

CueKind errorKind(std::size_t limb, const LimbError& e) noexcept;

// The error a named limb is told by: its own, but a segment of the back by the whole back's (the
// offsets of both segments summed, the line from the hips to the shoulders): the words are the
// back's either way, and tracked from depth one segment may read the tracker's tilt where the
// other carries the lean (brush knee's forward lean at the upper back, 12-15 degrees, named by
// the lower back, which read 13-17 degrees sideways: told "do not lean sideways").
LimbError toldError(const LimbErrors& errors, std::size_t named) noexcept;

// The other side's limb has the same kind of error, mirrored, and at least kMinNamedDegrees: both
// are named together ("Keep your upper arms at your sides").
bool mirroredToo(const LimbErrors& errors, std::size_t limb, CueKind kind) noexcept;

// A routine author's own words for a limb and a kind of error (SPEC §9): they replace ours.
struct AuthoredCue {
  std::size_t limb = kNoLimb;
  CueKind kind = CueKind::None;
  std::string_view text;
};

// The words of cue (its kind, limb and bothSides set), given the expert's pose at the moment
// (a hanging upper arm pushed forward is "at your sides", a raised one is "back"). An authored
// text for the same limb (or its mirror, when bothSides) and kind wins.
void wordCue(Cue& cue, const Skeleton& expert, std::span<const AuthoredCue> authored = {}) noexcept;

inline constexpr std::string_view kPraiseText = "Good, keep going";
inline constexpr std::string_view kLastPraiseText = "Well done";

}  // namespace tandem::coaching
