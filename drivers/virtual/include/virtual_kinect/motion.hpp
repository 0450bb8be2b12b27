#pragma once
// Motion of the virtual person (SPEC §3.2): a pose model with joint angles for the arms and trunk
// and foot placements (solved by two-bone IK) for the legs; keyframe clips of the paper's six
// exercises, each with its typical mistake; and a per-person performance (size, tempo as a smooth
// time warp, amplitude, start delay, posture and sway) drawn reproducibly from a seed.
//
// The mistakes (SPEC §3.2 for the first four, ours for the Tai Chi forms):
//   vertical-press: the back inclines backwards (about 18 degrees) while pressing;
//   marching: a stiff-legged march: the foot swings forward and only ~16 cm up, the knee
//     bending about 25 degrees instead of 90 (with the thigh horizontal);
//   bar-curl: the whole arm swings forward with the curl (shoulder flexion up to ~55 degrees) and
//     the trunk rocks back, instead of the upper arms staying at the sides;
//   horse-stance: the feet stay too close (about hip width instead of twice shoulder width) and
//     the knees point outwards to compensate;
//   brush-knee: the upper body leans forward over the front knee (~22 degrees) and the brushing
//     hand stops at the belly instead of sweeping past the knee, a typical beginner's fault;
//   horse-mane: no waist turn and no bow stance (feet stay parallel, legs nearly straight) and the
//     rising arm is thrown above the head instead of stopping at eye level.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/skeleton.hpp"
#include "virtual_kinect/body.hpp"

namespace tandem::virt {

enum class Exercise : std::uint8_t { BarCurl, HorseStance, Marching, VerticalPress, BrushKnee, HorseMane };
inline constexpr std::array kExercises = {Exercise::BarCurl,       Exercise::HorseStance,
                                          Exercise::Marching,      Exercise::VerticalPress,
                                          Exercise::BrushKnee,     Exercise::HorseMane};
std::string_view exerciseName(Exercise e);
std::optional<Exercise> exerciseByName(std::string_view name);

// Angles in degrees. Arm: flex raises the arm forwards, abd sideways, twist turns the humerus
// (and so the plane in which the elbow bends), elbow is the elbow's flexion.
struct ArmPose {
  float flex = 0, abd = 8, twist = 0, elbow = 10;
};
// Leg: the ankle's target relative to its rest spot under the hip (x outwards, z forwards, lift
// up; metres for a 1.75 m person, scaled with stature), the knee's direction turned outwards by
// kneeOut, the foot turned outwards by footOut.
struct LegPose {
  float out = 0, fwd = 0, lift = 0, kneeOut = 0, footOut = 8;
};
struct PoseParams {
  float yaw = 0;           // whole body about the vertical (degrees, + turns to the left)
  float shiftX = 0, shiftZ = 0;  // pelvis over the floor (metres at 1.75 m, scaled)
  float drop = 0;          // pelvis lowered by this fraction of the leg length
  float lean = 0, side = 0, twist = 0;  // trunk: forward, to the left, chest turned left (deg)
  float headPitch = 0;     // nod down (deg)
  ArmPose armL, armR;
  LegPose legL, legR;
};

// A + (B - A) t for every field.
PoseParams lerp(const PoseParams& a, const PoseParams& b, float t);
// origin + (p - origin) * k: the amplitude of a motion about its start pose.
PoseParams scaledAbout(const PoseParams& p, const PoseParams& origin, float k);
PoseParams plus(const PoseParams& a, const PoseParams& b);
// Every field zero (not the neutral pose, whose arms and feet have default angles): offsets.
PoseParams zeroPose();

// Joint positions in the room frame (camera.hpp), the person standing at the origin facing +z.
std::array<Vec3, kJointCount> poseJoints(const PoseParams& p, const BodyDimensions& d) noexcept;

// A keyframe: reach pose in `move` seconds (eased in and out), then hold it for `hold` seconds.
struct Keyframe {
  PoseParams pose;
  float move = 1.0f;
  float hold = 0.0f;
};

// One cycle of an exercise, starting and ending in its start pose; it loops.
class KeyframeClip {
 public:
  explicit KeyframeClip(std::vector<Keyframe> keys);
  float cycleSeconds() const { return cycle_; }
  PoseParams at(double seconds) const noexcept;
  const PoseParams& startPose() const { return keys_.front().pose; }

 private:
  std::vector<Keyframe> keys_;
  std::vector<float> startTimes_;
  float cycle_ = 0;
};

KeyframeClip exerciseClip(Exercise e, bool mistake);

// Anything that gives the 20 room-frame joints at a time: keyframe performances, BVH clips.
class MotionSource {
 public:
  virtual ~MotionSource() = default;
  virtual std::array<Vec3, kJointCount> jointsAt(double seconds) const noexcept = 0;
  virtual const BodyShape& shape() const noexcept = 0;
};

// How one person differs from another (SPEC §3.2 "per-run variation").
struct PersonVariation {
  BodyShape shape;
  float tempo = 1.0f;        // > 1 is faster
  std::array<float, 3> warpAmp{};    // time-warp harmonics (seconds)
  std::array<float, 3> warpPeriod{}; // seconds
  std::array<float, 3> warpPhase{};
  float amplitude = 1.0f;    // scales the motion away from neutral
  float startDelay = 0.0f;   // seconds standing in the start pose
  PoseParams posture = zeroPose();  // small personal offsets added to every pose
  float swayAmp = 0.0f;      // metres, slow pelvis sway
  std::uint64_t seed = 0;

  // Performance time of wall time t: monotonic (its derivative stays above 0.5 tempo).
  double warp(double seconds) const noexcept;
  // Seed 0 is the canonical person: stature 1.75, breadth 1, no warp, no delay.
  static PersonVariation fromSeed(std::uint64_t seed);
};

// A person performing a clip.
class Performance final : public MotionSource {
 public:
  Performance(KeyframeClip clip, const PersonVariation& person);
  std::array<Vec3, kJointCount> jointsAt(double seconds) const noexcept override;
  const BodyShape& shape() const noexcept override { return person_.shape; }
  PoseParams poseAt(double seconds) const noexcept;
  const PersonVariation& person() const { return person_; }
  const BodyDimensions& dimensions() const { return dims_; }
  // Wall time of the whole clip once with this person's tempo and delay (approximately).
  double cycleWallSeconds() const;
  // The clip's own length, and how far into the clip (its cycles one after another) the person
  // is at a wall time.
  double clipCycleSeconds() const { return clip_.cycleSeconds(); }
  double performanceSeconds(double wallSeconds) const noexcept;

 private:
  KeyframeClip clip_;
  PersonVariation person_;
  BodyDimensions dims_;
};

}  // namespace tandem::virt
