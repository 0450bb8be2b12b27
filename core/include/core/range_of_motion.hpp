#pragma once
// Range of motion (SPEC §8, §7.2): the joint angles a physiotherapist measures, in degrees, from
// one skeleton in the body frame (body_frame.hpp: x the person's left to right, y up, z = x cross
// y, so the person faces -z). Left and right are the person's.
//
// Each angle is a plain geometric one of the skeleton's limbs:
//  - elbow and knee flexion: the angle between the two bones at the joint (0 = straight);
//  - hip and shoulder flexion: the thigh's (upper arm's) angle from straight down, towards the
//    front, in the sagittal plane (y, -z); shoulder abduction: the upper arm's angle from straight
//    down, outwards, in the frontal plane (x, y). A limb that lies mostly across the plane (its
//    projection shorter than kPlaneShare of it) has no angle in that plane in that frame: an arm
//    held out to the side has no defined flexion. An arm's angles run from -135 to 225 degrees,
//    so that one raised overhead and a little past (190) is not -170;
//  - trunk lean: the spine's (HipCenter to ShoulderCenter) angle from up, forwards positive;
//    trunk rotation: the shoulder line's turn about up from the body frame's x, to the left
//    positive (the body frame's x is the calibration pose's hips and shoulders).
// The range of a repetition is the largest minus the smallest angle over its frames.
//
// A hip further than kPelvisTwistDeg off the pelvis (turned about the trunk's up away from the
// other hip's mirror image) is put back on it as that image, its leg re-hung from it, before the
// angles are read: the fused hip a sensor reported on the lifted thigh.
//
// A thigh behind the body by more than kHipExtensionLimit is not a pose a person takes (normal
// hip extension is about 30 degrees; the allowance is the tracker's noise): it is a leg the
// tracker flipped front to back, seen in a raised knee, and its flexion is undefined in that
// frame rather than a range of 150 degrees.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>

#include "core/skeleton.hpp"

namespace tandem {

enum class MotionAngle : std::uint8_t {
  ElbowFlexionLeft, ElbowFlexionRight,
  ShoulderFlexionLeft, ShoulderFlexionRight,
  ShoulderAbductionLeft, ShoulderAbductionRight,
  HipFlexionLeft, HipFlexionRight,
  KneeFlexionLeft, KneeFlexionRight,
  TrunkLean, TrunkRotation,
};
inline constexpr std::size_t kMotionAngleCount = 12;

inline constexpr std::array<std::string_view, kMotionAngleCount> kMotionAngleNames = {
    "left elbow flexion",       "right elbow flexion",     "left shoulder flexion",
    "right shoulder flexion",   "left shoulder abduction", "right shoulder abduction",
    "left hip flexion",         "right hip flexion",       "left knee flexion",
    "right knee flexion",       "trunk lean",              "trunk rotation",
};
constexpr std::string_view motionAngleName(std::size_t a) { return kMotionAngleNames[a]; }
std::optional<std::size_t> motionAngleByName(std::string_view name);

// Per angle, degrees; NaN where the angle is undefined in that frame.
using MotionAngles = std::array<float, kMotionAngleCount>;

// Below this share of its length in a plane, a limb's angle in that plane is undefined (53
// degrees out of the plane: the angle's error grows as 1 / cos of that, and an arm raised
// forward beyond it has no abduction; doc/tuning.md "Range of motion").
inline constexpr float kPlaneShare = 0.6f;
// The shoulder line's share in the horizontal plane below which the trunk has no rotation (60
// degrees of sideways tilt: a lean that steep is not a turn).
inline constexpr float kShoulderLinePlaneShare = 0.5f;
inline constexpr float kHipExtensionLimit = 35.0f;  // degrees behind straight down
// Beyond this turn apart (degrees, about the trunk's up) the two hips are not where the pelvis
// holds them, and one is put back on it (range_of_motion.cpp).
inline constexpr float kPelvisTwistDeg = 45.0f;

MotionAngles motionAngles(const Skeleton& inBodyFrame) noexcept;

// The running extent of each angle over a stretch of frames; the range is max - min (0 where the
// angle was never defined).
struct AngleExtent {
  MotionAngles lo, hi;
  AngleExtent() noexcept { reset(); }
  void reset() noexcept {
    lo.fill(std::numeric_limits<float>::infinity());
    hi.fill(-std::numeric_limits<float>::infinity());
  }
  void add(const MotionAngles& a) noexcept {
    for (std::size_t k = 0; k < kMotionAngleCount; ++k) {
      if (std::isnan(a[k])) continue;
      lo[k] = std::fmin(lo[k], a[k]);
      hi[k] = std::fmax(hi[k], a[k]);
    }
  }
  MotionAngles ranges() const noexcept {
    MotionAngles r;
    for (std::size_t k = 0; k < kMotionAngleCount; ++k) r[k] = hi[k] >= lo[k] ? hi[k] - lo[k] : 0;
    return r;
  }
};

// A running median of each angle over its last kAngleMedianFrames defined values (a sixth of a
// second at 30 Hz): one mistracked frame does not become a repetition's extreme; then the mean of
// the last kAngleMeanFrames medians: a range is a maximum minus a minimum, which the jitter left
// in the median widens (the virtual people's bar curl elbows by 3.7 degrees on average, 2.7 with
// the mean; doc/tuning.md), where a repetition's turning points, seconds apart, move by well
// under a degree. Each stage has a value only where most of its window has one: an angle seen in
// a frame or a short burst between frames it is undefined in is a glimpse, not a held pose,
// unless it continues the angle last held within kGlimpseJumpDeg (chosen on virtual people 2-3
// from depth; doc/tuning.md "Range of motion").
inline constexpr std::size_t kAngleMedianFrames = 5;
inline constexpr std::size_t kAngleMeanFrames = 5;
inline constexpr float kGlimpseJumpDeg = 25.0f;
// Every angle undefined (NaN: not seen, not worked).
constexpr MotionAngles undefinedAngles() noexcept {
  MotionAngles a{};
  a.fill(std::numeric_limits<float>::quiet_NaN());
  return a;
}
class AngleSmoother {
 public:
  void reset() noexcept {
    filled_ = next_ = meanFilled_ = meanNext_ = 0;
    held_ = undefinedAngles();
  }
  MotionAngles push(const MotionAngles& a) noexcept;

 private:
  std::array<MotionAngles, kAngleMedianFrames> last_{};
  std::size_t filled_ = 0, next_ = 0;
  std::array<MotionAngles, kAngleMeanFrames> medians_{};
  std::size_t meanFilled_ = 0, meanNext_ = 0;
  MotionAngles held_ = undefinedAngles();  // each angle's last smoothed value
};

}  // namespace tandem
