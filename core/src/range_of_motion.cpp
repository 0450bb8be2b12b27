#include "core/range_of_motion.hpp"

#include <algorithm>
#include <initializer_list>
#include <numbers>
#include <span>

#include "core/base/statistics.hpp"

namespace tandem {
namespace {

constexpr float kDegrees = 180.0f / std::numbers::pi_v<float>;
const Vec3 kUp = Vec3::UnitY();
const Vec3 kForward = -Vec3::UnitZ();
const Vec3 kRight = Vec3::UnitX();

Vec3 bone(const Skeleton& s, Joint from, Joint to) { return s[index(to)] - s[index(from)]; }

float between(const Vec3& a, const Vec3& b) {
  const float n = a.norm() * b.norm();
  if (n <= 0) return std::numeric_limits<float>::quiet_NaN();
  return std::acos(std::clamp(a.dot(b) / n, -1.0f, 1.0f)) * kDegrees;
}

// The angle of v from straight down towards `toward`, in the plane of up and `toward`.
float fromDown(const Vec3& v, const Vec3& toward) {
  const float a = v.dot(toward), d = -v.dot(kUp);
  const float n = v.norm();
  if (n <= 0 || std::hypot(a, d) < kPlaneShare * n) return std::numeric_limits<float>::quiet_NaN();
  return std::atan2(a, d) * kDegrees;
}

// An arm's fromDown(), continuous through overhead: an arm raised past straight up (a press's
// top) goes on to 190 degrees rather than jumping to -170, which made a range of nearly 360.
// The cut lies at -135, between the furthest an arm goes the other way (extension behind, about
// -60; across the chest, -90) and an arm overhead a little past straight up (-170, now 190).
constexpr float kArmAngleCut = -135.0f;
float armFromDown(const Vec3& v, const Vec3& toward) {
  const float a = fromDown(v, toward);
  return a < kArmAngleCut ? a + 360.0f : a;
}

// A joint moved from `was` to `now` takes the limbs hung from it along (SPEC §6 step 5): a fused
// joint lies on the ray from its fused parent through the sensors' weighted mean report, at the
// limb's length, so the limb is re-hung where that ray meets the limb's length from the moved
// parent (the mean report itself, where the sensors agree on the limb's length).
void rehang(Skeleton& s, std::size_t joint, Vec3 now) noexcept {
  Vec3 was = s[joint];
  s[joint] = now;
  for (std::size_t child = joint + 1; child < kJointCount && parentOf(child) == int(joint);
       joint = child++) {
    const Vec3 limb = s[child] - was;
    const float length = limb.norm();
    was = s[child];
    if (length <= 0) {
      s[child] = now;
      continue;
    }
    // |was' + t u - now| = length for the ray from the old parent was' along u, t > 0.
    const Vec3 u = limb / length, from = (was - limb) - now;
    const float b = u.dot(from), c = from.squaredNorm() - length * length;
    const float disc = b * b - c;
    s[child] = disc >= 0 && -b + std::sqrt(disc) > 0 ? Vec3(was - limb + (-b + std::sqrt(disc)) * u)
                                                     : Vec3(now + limb);
    now = s[child];
  }
}

// The pelvis holds the hips either side of HipCenter, pointing opposite ways across the trunk
// whatever its turn, lean or bend: about the trunk's up (HipCenter to ShoulderCenter) they turn
// more than kPelvisTwistDeg apart in under 0.2 % of the frames of real Kinect skeletons
// (UTKinect, UTD-MHAD). Beyond it one hip was pulled off the pelvis: a sensor's hip snapped onto
// the thigh lifted in front of it and reported Tracked, which eq. 1 of the vote does not weigh
// down, as the thigh is the hip's own limb (doc/tuning.md "Range of motion"). The hip nearer
// the body frame's across is the pelvis's; the other becomes its mirror image through the
// trunk's midplane, and its leg is re-hung from it.
void ontoPelvis(Skeleton& s) noexcept {
  const Vec3 c = s[index(Joint::HipCenter)];
  const Vec3 trunk = s[index(Joint::ShoulderCenter)] - c;
  if (trunk.norm() <= 0) return;
  const Vec3 up = trunk.normalized();
  const Vec3 l = s[index(Joint::HipLeft)] - c, r = s[index(Joint::HipRight)] - c;
  const Vec3 lAcross = l - l.dot(up) * up, rAcross = r - r.dot(up) * up;
  if (lAcross.norm() <= 0 || rAcross.norm() <= 0 || between(-lAcross, rAcross) <= kPelvisTwistDeg)
    return;
  auto offAcross = [](const Vec3& v, const Vec3& across) {
    return std::atan2(std::fabs(v.dot(kForward)), v.dot(across));
  };
  const bool keepLeft = offAcross(l, -kRight) <= offAcross(r, kRight);
  const Vec3& kept = keepLeft ? l : r;
  const Vec3 across = (keepLeft ? lAcross : rAcross).normalized();
  const Vec3 image = kept - 2 * kept.dot(across) * across;
  const float length = (keepLeft ? r : l).norm();
  rehang(s, index(keepLeft ? Joint::HipRight : Joint::HipLeft), c + image * (length / image.norm()));
}

}  // namespace

std::optional<std::size_t> motionAngleByName(std::string_view name) {
  for (std::size_t a = 0; a < kMotionAngleCount; ++a)
    if (kMotionAngleNames[a] == name) return a;
  return std::nullopt;
}

MotionAngles motionAngles(const Skeleton& fused) noexcept {
  Skeleton s = fused;
  ontoPelvis(s);
  MotionAngles out;
  auto set = [&](MotionAngle a, float v) { out[static_cast<std::size_t>(a)] = v; };
  // An angle from a joint the sensor did not see (Inferred or NotTracked) is a guess, often an
  // extreme: undefined in that frame.
  auto seen = [&](std::initializer_list<Joint> joints) {
    for (Joint j : joints)
      if (s.state[index(j)] != TrackingState::Tracked) return false;
    return true;
  };
  constexpr float kUndefined = std::numeric_limits<float>::quiet_NaN();
  // Outwards is -x on the left side and +x on the right.
  for (float side : {-1.0f, 1.0f}) {
    const bool left = side < 0;
    const Joint sh = left ? Joint::ShoulderLeft : Joint::ShoulderRight;
    const Joint el = left ? Joint::ElbowLeft : Joint::ElbowRight;
    const Joint wr = left ? Joint::WristLeft : Joint::WristRight;
    const Joint hp = left ? Joint::HipLeft : Joint::HipRight;
    const Joint kn = left ? Joint::KneeLeft : Joint::KneeRight;
    const Joint an = left ? Joint::AnkleLeft : Joint::AnkleRight;
    const Vec3 upperArm = bone(s, sh, el), thigh = bone(s, hp, kn);
    const bool arm = seen({sh, el}), leg = seen({hp, kn});
    set(left ? MotionAngle::ElbowFlexionLeft : MotionAngle::ElbowFlexionRight,
        arm && seen({wr}) ? between(upperArm, bone(s, el, wr)) : kUndefined);
    set(left ? MotionAngle::KneeFlexionLeft : MotionAngle::KneeFlexionRight,
        leg && seen({an}) ? between(thigh, bone(s, kn, an)) : kUndefined);
    set(left ? MotionAngle::ShoulderFlexionLeft : MotionAngle::ShoulderFlexionRight,
        arm ? armFromDown(upperArm, kForward) : kUndefined);
    set(left ? MotionAngle::ShoulderAbductionLeft : MotionAngle::ShoulderAbductionRight,
        arm ? armFromDown(upperArm, side * kRight) : kUndefined);
    const float hip = fromDown(thigh, kForward);
    set(left ? MotionAngle::HipFlexionLeft : MotionAngle::HipFlexionRight,
        !leg || hip < -kHipExtensionLimit ? kUndefined : hip);
  }
  const Vec3 spine = bone(s, Joint::HipCenter, Joint::ShoulderCenter);
  set(MotionAngle::TrunkLean, seen({Joint::HipCenter, Joint::ShoulderCenter})
                                  ? -fromDown(-spine, kForward)
                                  : kUndefined);
  const Vec3 shoulders = bone(s, Joint::ShoulderLeft, Joint::ShoulderRight);
  const float across = shoulders.dot(kRight), ahead = shoulders.dot(kForward);
  set(MotionAngle::TrunkRotation,
      !seen({Joint::ShoulderLeft, Joint::ShoulderRight}) ||
              std::hypot(across, ahead) < kShoulderLinePlaneShare * shoulders.norm()
          ? kUndefined
          : std::atan2(ahead, across) * kDegrees);
  return out;
}

MotionAngles AngleSmoother::push(const MotionAngles& a) noexcept {
  constexpr float kUndefined = std::numeric_limits<float>::quiet_NaN();
  last_[next_] = a;
  next_ = (next_ + 1) % kAngleMedianFrames;
  filled_ = std::min(filled_ + 1, kAngleMedianFrames);
  MotionAngles out;
  for (std::size_t k = 0; k < kMotionAngleCount; ++k) {
    std::array<float, kAngleMedianFrames> v{};
    std::size_t n = 0;
    for (std::size_t i = 0; i < filled_; ++i)
      if (!std::isnan(last_[i][k])) v[n++] = last_[i][k];
    // Held, not glimpsed (doc/tuning.md "Range of motion"): a value is the median of the window
    // where most of the window has one, or where the few it has continue the angle last held
    // (within kGlimpseJumpDeg). A sensor that sees a joint now and then, between frames it only
    // infers, can place it where it does not stay (a bar curl's elbow at its top read 168-176
    // degrees in such frames, 135 true), but it also reads it right there (horse mane's arm at
    // its top, 103 against 103): only a glimpse that jumps from the angle held is left out.
    const float m = n > 0 ? median(std::span(v).first(n)) : kUndefined;
    const bool continues =
        n > 0 && !std::isnan(held_[k]) && std::fabs(m - held_[k]) <= kGlimpseJumpDeg;
    out[k] = 2 * n > filled_ || continues ? m : kUndefined;
  }
  medians_[meanNext_] = out;
  meanNext_ = (meanNext_ + 1) % kAngleMeanFrames;
  meanFilled_ = std::min(meanFilled_ + 1, kAngleMeanFrames);
  for (std::size_t k = 0; k < kMotionAngleCount; ++k) {
    if (std::isnan(out[k])) continue;  // undefined now: not carried from the frames before
    float sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < meanFilled_; ++i) {
      if (std::isnan(medians_[i][k])) continue;
      sum += medians_[i][k];
      ++n;
    }
    // Likewise the mean: a burst of a few defined frames amid undefined ones is not held (brush
    // knee's arm, unseen, then for five frames placed raised across the head as the tracker
    // found it again: an abduction of -117 degrees where the truth's arm hung at -1).
    out[k] = 2 * n > meanFilled_ ? sum / float(n) : kUndefined;
  }
  for (std::size_t k = 0; k < kMotionAngleCount; ++k)
    if (!std::isnan(out[k])) held_[k] = out[k];
  return out;
}

}  // namespace tandem
