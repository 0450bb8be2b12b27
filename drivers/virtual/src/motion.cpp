#include <Eigen/Geometry>

#include "virtual_kinect/motion.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

namespace tandem::virt {

namespace {

constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;
constexpr std::size_t kPoseFloats = sizeof(PoseParams) / sizeof(float);
static_assert(sizeof(PoseParams) == kPoseFloats * sizeof(float), "PoseParams is all floats");
using PoseArray = std::array<float, kPoseFloats>;

Mat3 rx(float deg) { return Eigen::AngleAxisf(deg * kDeg, Vec3::UnitX()).toRotationMatrix(); }
Mat3 ry(float deg) { return Eigen::AngleAxisf(deg * kDeg, Vec3::UnitY()).toRotationMatrix(); }
Mat3 rz(float deg) { return Eigen::AngleAxisf(deg * kDeg, Vec3::UnitZ()).toRotationMatrix(); }

// Two-bone IK: the knee (or elbow) for a chain root -> target with lengths a, b, bending towards
// pole. The target is pulled in when out of reach.
void twoBone(const Vec3& root, const Vec3& target, float a, float b, const Vec3& pole, Vec3& mid,
             Vec3& end) {
  Vec3 dv = target - root;
  float d = dv.norm();
  const Vec3 u = d > 1e-6f ? Vec3(dv / d) : Vec3(-Vec3::UnitY());
  d = std::clamp(d, std::fabs(a - b) + 1e-4f, a + b - 1e-4f);
  const float x = (a * a - b * b + d * d) / (2.0f * d);
  const float y = std::sqrt(std::max(0.0f, a * a - x * x));
  Vec3 w = pole - u * pole.dot(u);
  w = w.norm() > 1e-6f ? Vec3(w.normalized()) : Vec3(u.unitOrthogonal());
  mid = root + u * x + w * y;
  end = root + u * d;
}

// Minimum-jerk ease in and out.
float ease(float t) {
  t = std::clamp(t, 0.0f, 1.0f);
  return t * t * t * (10.0f + t * (-15.0f + 6.0f * t));
}

}  // namespace

std::string_view exerciseName(Exercise e) {
  switch (e) {
    case Exercise::BarCurl: return "bar-curl";
    case Exercise::HorseStance: return "horse-stance";
    case Exercise::Marching: return "marching";
    case Exercise::VerticalPress: return "vertical-press";
    case Exercise::BrushKnee: return "brush-knee";
    case Exercise::HorseMane: return "horse-mane";
  }
  return "?";
}

std::optional<Exercise> exerciseByName(std::string_view name) {
  for (Exercise e : kExercises)
    if (exerciseName(e) == name) return e;
  return std::nullopt;
}

PoseParams lerp(const PoseParams& a, const PoseParams& b, float t) {
  auto x = std::bit_cast<PoseArray>(a);
  const auto y = std::bit_cast<PoseArray>(b);
  for (std::size_t i = 0; i < kPoseFloats; ++i) x[i] += (y[i] - x[i]) * t;
  return std::bit_cast<PoseParams>(x);
}

PoseParams scaledAbout(const PoseParams& p, const PoseParams& origin, float k) {
  return lerp(origin, p, k);
}

PoseParams zeroPose() { return std::bit_cast<PoseParams>(PoseArray{}); }

PoseParams plus(const PoseParams& a, const PoseParams& b) {
  auto x = std::bit_cast<PoseArray>(a);
  const auto y = std::bit_cast<PoseArray>(b);
  for (std::size_t i = 0; i < kPoseFloats; ++i) x[i] += y[i];
  return std::bit_cast<PoseParams>(x);
}

std::array<Vec3, kJointCount> poseJoints(const PoseParams& p, const BodyDimensions& d) noexcept {
  std::array<Vec3, kJointCount> j{};
  const float s = d.scale();
  const Mat3 yaw = ry(p.yaw);
  const Mat3 lower = yaw * ry(p.twist * 0.3f) * rx(p.lean * 0.5f) * rz(-p.side * 0.5f);
  const Mat3 upper = yaw * ry(p.twist) * rx(p.lean) * rz(-p.side);

  // Pelvis, then lower it further when a foot target is out of the leg's reach (feet stay planted).
  Vec3 hc(p.shiftX * s, d.legLength() + d.hipDrop - p.drop * d.legLength(), p.shiftZ * s);
  const float reach = d.thigh + d.shin - 2e-3f;
  auto ankleTarget = [&](const LegPose& l, float sign) {
    return Vec3(sign * (d.hipHalfWidth + l.out * s), d.ankleHeight + l.lift * s, l.fwd * s);
  };
  const Vec3 targetL = ankleTarget(p.legL, 1.0f);
  const Vec3 targetR = ankleTarget(p.legR, -1.0f);
  float extraDrop = 0.0f;
  for (int k = 0; k < 2; ++k) {
    const float sign = k == 0 ? 1.0f : -1.0f;
    const Vec3 hip = hc + yaw * Vec3(sign * d.hipHalfWidth, -d.hipDrop, 0.0f);
    const Vec3 t = k == 0 ? targetL : targetR;
    const Vec3 dv = t - hip;
    const float horiz2 = dv.x() * dv.x() + dv.z() * dv.z();
    if (dv.squaredNorm() > reach * reach && horiz2 < reach * reach) {
      extraDrop = std::max(extraDrop, (hip.y() - t.y()) - std::sqrt(reach * reach - horiz2));
    }
  }
  hc.y() -= extraDrop;

  j[index(Joint::HipCenter)] = hc;
  j[index(Joint::Spine)] = hc + lower * Vec3(0.0f, d.spineLower, 0.0f);
  const Vec3 sc = j[index(Joint::Spine)] + upper * Vec3(0.0f, d.spineUpper, 0.0f);
  j[index(Joint::ShoulderCenter)] = sc;
  j[index(Joint::Head)] = sc + upper * rx(p.headPitch) * Vec3(0.0f, d.neckHead, 0.008f * d.stature);

  struct ArmSide { Joint sh, el, wr, hd; const ArmPose* a; float sign; };
  for (const ArmSide& side : {ArmSide{Joint::ShoulderLeft, Joint::ElbowLeft, Joint::WristLeft,
                                      Joint::HandLeft, &p.armL, 1.0f},
                              ArmSide{Joint::ShoulderRight, Joint::ElbowRight, Joint::WristRight,
                                      Joint::HandRight, &p.armR, -1.0f}}) {
    const ArmPose& a = *side.a;
    const Vec3 sh = sc + upper * Vec3(side.sign * d.shoulderHalfWidth, -d.shoulderDrop, 0.0f);
    const Mat3 r = upper * rz(side.sign * a.abd) * rx(-a.flex) * ry(side.sign * a.twist);
    const Vec3 up = r * Vec3(0.0f, -1.0f, 0.0f);
    const Vec3 hinge = r * Vec3(-1.0f, 0.0f, 0.0f);
    const Vec3 fore = Eigen::AngleAxisf(a.elbow * kDeg, hinge) * up;
    j[index(side.sh)] = sh;
    j[index(side.el)] = sh + up * d.upperArm;
    j[index(side.wr)] = j[index(side.el)] + fore * d.forearm;
    j[index(side.hd)] = j[index(side.wr)] + fore * d.hand;
  }

  struct LegSide { Joint hip, kn, an, ft; const LegPose* l; Vec3 target; float sign; };
  for (const LegSide& side : {LegSide{Joint::HipLeft, Joint::KneeLeft, Joint::AnkleLeft,
                                      Joint::FootLeft, &p.legL, targetL, 1.0f},
                              LegSide{Joint::HipRight, Joint::KneeRight, Joint::AnkleRight,
                                      Joint::FootRight, &p.legR, targetR, -1.0f}}) {
    const Vec3 hip = hc + yaw * Vec3(side.sign * d.hipHalfWidth, -d.hipDrop, 0.0f);
    const Vec3 pole = yaw * ry(side.sign * side.l->kneeOut) * Vec3(0.0f, 0.0f, 1.0f);
    Vec3 knee, ankle;
    twoBone(hip, side.target, d.thigh, d.shin, pole, knee, ankle);
    const Vec3 footDir = yaw * ry(side.sign * side.l->footOut) * Vec3(0.0f, -0.27f, 1.0f).normalized();
    j[index(side.hip)] = hip;
    j[index(side.kn)] = knee;
    j[index(side.an)] = ankle;
    j[index(side.ft)] = ankle + footDir * d.footLength;
  }
  return j;
}

KeyframeClip::KeyframeClip(std::vector<Keyframe> keys) : keys_(std::move(keys)) {
  if (keys_.empty()) keys_.push_back({});
  Keyframe closing = keys_.front();
  closing.hold = 0.0f;
  keys_.push_back(closing);
  float t = 0.0f;
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (i > 0) t += keys_[i].move;
    startTimes_.push_back(t);  // time the pose is reached
    t += keys_[i].hold;
  }
  cycle_ = std::max(t, 0.1f);
}

PoseParams KeyframeClip::at(double seconds) const noexcept {
  double t = std::fmod(seconds, static_cast<double>(cycle_));
  if (t < 0) t += cycle_;
  const auto tf = static_cast<float>(t);
  for (std::size_t i = 1; i < keys_.size(); ++i) {
    const float reached = startTimes_[i];
    const float begin = reached - keys_[i].move;
    if (tf < begin) return keys_[i - 1].pose;  // holding key i-1
    if (tf < reached) return lerp(keys_[i - 1].pose, keys_[i].pose, ease((tf - begin) / keys_[i].move));
  }
  return keys_.back().pose;
}

// ---- the six exercises (SPEC §3.2; the paper's videos for the forms) ----

namespace {

ArmPose arm(float flex, float abd, float twist, float elbow) { return {flex, abd, twist, elbow}; }
LegPose leg(float out, float fwd, float lift, float kneeOut = 0, float footOut = 8) {
  return {out, fwd, lift, kneeOut, footOut};
}

KeyframeClip barCurl(bool mistake) {
  PoseParams start;
  start.armL = start.armR = arm(4, 6, 0, 12);
  PoseParams top = start;
  top.armL = top.armR = arm(3, 5, 0, 140);
  if (mistake) {  // the whole arm swings up, the trunk rocks back
    top.armL = top.armR = arm(55, 10, 0, 130);
    top.lean = -9;
  }
  return KeyframeClip({{start, 1.5f, 0.8f}, {top, 1.3f, 0.5f}});
}

KeyframeClip horseStance(bool mistake) {
  PoseParams start;
  start.armL = start.armR = arm(-35, 12, 0, 110);  // fists chambered at the hips
  const float out = mistake ? 0.08f : 0.33f;
  const float kneeOut = mistake ? 48.0f : 12.0f;
  const float footOut = mistake ? 32.0f : 15.0f;
  PoseParams liftL = start;
  liftL.legL = leg(out * 0.5f, 0, 0.09f);
  liftL.shiftX = -0.03f;
  PoseParams outL = start;
  outL.legL = leg(out, 0, 0, 0, footOut);
  PoseParams liftR = outL;
  liftR.legR = leg(out * 0.5f, 0, 0.09f);
  liftR.shiftX = 0.03f;
  PoseParams wide = outL;
  wide.legR = leg(out, 0, 0, 0, footOut);
  PoseParams sunk = wide;
  sunk.drop = mistake ? 0.13f : 0.16f;
  sunk.legL.kneeOut = sunk.legR.kneeOut = kneeOut;
  PoseParams backR = wide;
  backR.legR = leg(out * 0.5f, 0, 0.09f);
  backR.shiftX = 0.03f;
  PoseParams backL = outL;
  backL.legL = leg(out * 0.5f, 0, 0.09f);
  backL.shiftX = -0.03f;
  return KeyframeClip({{start, 0.5f, 1.0f},
                       {liftL, 0.5f, 0.0f},
                       {outL, 0.5f, 0.3f},
                       {liftR, 0.5f, 0.0f},
                       {wide, 0.5f, 0.4f},
                       {sunk, 1.2f, 3.0f},
                       {wide, 1.0f, 0.4f},
                       {backR, 0.5f, 0.0f},
                       {outL, 0.5f, 0.3f},
                       {backL, 0.5f, 0.0f}});
}

KeyframeClip marching(bool mistake) {
  PoseParams start;
  start.armL = start.armR = arm(0, 8, 0, 60);
  const float lift = mistake ? 0.16f : 0.43f;  // 0.43 m at 1.75 m: the thigh horizontal
  const float fwd = mistake ? 0.42f : 0.41f;
  PoseParams upL = start;
  upL.legL = leg(0, fwd, lift);
  upL.armR = arm(35, 8, 0, 70);
  upL.armL = arm(-20, 8, 0, 60);
  upL.shiftX = 0.02f;
  PoseParams upR = start;
  upR.legR = leg(0, fwd, lift);
  upR.armL = arm(35, 8, 0, 70);
  upR.armR = arm(-20, 8, 0, 60);
  upR.shiftX = -0.02f;
  return KeyframeClip({{start, 0.5f, 0.3f},
                       {upL, 0.55f, 0.15f},
                       {start, 0.5f, 0.15f},
                       {upR, 0.55f, 0.15f}});
}

KeyframeClip verticalPress(bool mistake) {
  PoseParams start;
  start.armL = start.armR = arm(10, 88, 90, 95);  // the "goal post": forearms up
  PoseParams top = start;
  top.armL = top.armR = arm(8, 168, 90, 8);
  if (mistake) {  // the back inclines backwards
    start.lean = -6;
    top.lean = -18;
  }
  return KeyframeClip({{start, 1.6f, 0.8f}, {top, 1.4f, 0.6f}});
}

// The same pose on the other side of the body: the Tai Chi forms repeat each step mirrored.
PoseParams mirrored(PoseParams p) {
  std::swap(p.armL, p.armR);
  std::swap(p.legL, p.legR);
  p.yaw = -p.yaw;
  p.side = -p.side;
  p.twist = -p.twist;
  p.shiftX = -p.shiftX;
  return p;
}

KeyframeClip brushKnee(bool mistake) {
  PoseParams start;
  start.armL = start.armR = arm(10, 10, 0, 25);
  // Left side: turn right, right hand circles up beside the ear, left hand across the chest.
  PoseParams prepL = start;
  prepL.yaw = -30;
  prepL.drop = 0.06f;
  prepL.armR = arm(25, 50, 10, 115);
  prepL.armL = arm(60, 5, -70, 95);  // across the chest
  prepL.legL = leg(-0.03f, 0.05f, 0.06f);
  prepL.shiftX = -0.05f;
  PoseParams brushL = start;
  brushL.yaw = 8;
  brushL.drop = 0.10f;
  brushL.shiftZ = 0.12f;
  brushL.lean = 4;
  brushL.legL = leg(0.04f, 0.42f, 0, 5, 0);
  brushL.legR = leg(0, -0.18f, 0, 0, 35);
  brushL.armL = arm(22, 16, 0, 8);    // swept down past the left knee, beside the thigh
  brushL.armR = arm(78, 4, 0, 22);    // pushed forward at chest height
  if (mistake) {
    brushL.lean = 22;
    brushL.armL = arm(45, -5, -10, 85);  // stops in front of the belly
  }
  // Right side, mirrored.
  PoseParams recover = start;
  recover.drop = 0.04f;
  return KeyframeClip({{start, 1.0f, 1.0f},
                       {prepL, 1.2f, 0.5f},
                       {brushL, 1.5f, 1.0f},
                       {recover, 1.2f, 0.6f},
                       {mirrored(prepL), 1.2f, 0.5f},
                       {mirrored(brushL), 1.5f, 1.0f}});
}

KeyframeClip horseMane(bool mistake) {
  PoseParams start;
  start.armL = start.armR = arm(10, 10, 0, 25);
  // Hold the ball on the right: right hand above at chest height, left hand below.
  PoseParams ballR = start;
  ballR.yaw = mistake ? 0.0f : -25.0f;
  ballR.drop = mistake ? 0.02f : 0.07f;
  ballR.armR = arm(60, 20, -70, 95);  // forearm across the chest, palm down
  ballR.armL = arm(35, -12, -50, 90);  // below, palm up
  ballR.legL = leg(-0.03f, 0.03f, mistake ? 0.0f : 0.06f);
  ballR.shiftX = -0.05f;
  // Part: step forward-left into a bow stance, left arm rises to eye level, right hand down.
  PoseParams partL = start;
  partL.yaw = mistake ? 0.0f : 25.0f;
  partL.drop = mistake ? 0.02f : 0.10f;
  partL.shiftZ = mistake ? 0.0f : 0.12f;
  partL.legL = mistake ? leg(0, 0, 0) : leg(0.14f, 0.40f, 0, 8, 20);
  partL.legR = mistake ? leg(0, 0, 0) : leg(0, -0.12f, 0, 0, 35);
  partL.armL = mistake ? arm(150, 25, 0, 20) : arm(98, 32, 0, 30);
  partL.armR = arm(14, 16, 0, 25);
  PoseParams recover = start;
  recover.drop = 0.04f;
  return KeyframeClip({{start, 1.0f, 1.0f},
                       {ballR, 1.2f, 0.5f},
                       {partL, 1.5f, 1.0f},
                       {recover, 1.0f, 0.4f},
                       {mirrored(ballR), 1.2f, 0.5f},
                       {mirrored(partL), 1.5f, 1.0f}});
}

}  // namespace

KeyframeClip exerciseClip(Exercise e, bool mistake) {
  switch (e) {
    case Exercise::BarCurl: return barCurl(mistake);
    case Exercise::HorseStance: return horseStance(mistake);
    case Exercise::Marching: return marching(mistake);
    case Exercise::VerticalPress: return verticalPress(mistake);
    case Exercise::BrushKnee: return brushKnee(mistake);
    case Exercise::HorseMane: return horseMane(mistake);
  }
  return barCurl(mistake);
}

// ---- a person ----

double PersonVariation::warp(double seconds) const noexcept {
  double tau = tempo * seconds;
  for (std::size_t k = 0; k < warpAmp.size(); ++k) {
    if (warpPeriod[k] <= 0.0f) continue;
    const double w = 2.0 * std::numbers::pi / warpPeriod[k];
    tau += warpAmp[k] * (std::sin(w * seconds + warpPhase[k]) - std::sin(warpPhase[k]));
  }
  return tau;
}

PersonVariation PersonVariation::fromSeed(std::uint64_t seed) {
  PersonVariation v;
  v.seed = seed;
  if (seed == 0) return v;
  // SplitMix64: well spread even for neighbouring seeds, and the same person with every
  // standard library (no std distributions).
  std::uint64_t state = seed * 0x632BE59BD9B4E019ull;
  auto u = [&state](float lo, float hi) {
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    const double x = static_cast<double>(z >> 11) * 0x1.0p-53;
    return lo + static_cast<float>(x) * (hi - lo);
  };
  v.shape.stature = u(1.50f, 1.95f);
  v.shape.breadth = u(0.85f, 1.25f);
  v.tempo = u(0.8f, 1.25f);
  for (std::size_t k = 0; k < v.warpAmp.size(); ++k) {
    v.warpPeriod[k] = u(2.5f, 9.0f);
    // Each harmonic's slope is at most 0.15 tempo: the warp's derivative stays >= 0.55 tempo.
    v.warpAmp[k] = u(0.3f, 1.0f) * 0.15f * v.tempo * v.warpPeriod[k] /
                   (2.0f * std::numbers::pi_v<float>);
    v.warpPhase[k] = u(0.0f, 2.0f * std::numbers::pi_v<float>);
  }
  v.amplitude = u(0.9f, 1.08f);
  v.startDelay = u(0.2f, 1.5f);
  // Personal posture: small offsets (posture starts all zero, see zeroPose()).
  v.posture.lean = u(-1.8f, 1.8f);
  v.posture.side = u(-1.2f, 1.2f);
  v.posture.headPitch = u(-3.6f, 3.6f);
  v.posture.armL.abd = u(-1.5f, 1.5f);
  v.posture.armR.abd = u(-1.5f, 1.5f);
  v.posture.armL.elbow = u(-2.5f, 2.5f);
  v.posture.armR.elbow = u(-2.5f, 2.5f);
  v.posture.legL.footOut = u(-2.5f, 3.5f);
  v.posture.legR.footOut = u(-2.5f, 3.5f);
  v.swayAmp = u(0.0f, 0.015f);
  return v;
}

Performance::Performance(KeyframeClip clip, const PersonVariation& person)
    : clip_(std::move(clip)), person_(person), dims_(dimensionsFor(person.shape)) {}

double Performance::performanceSeconds(double wallSeconds) const noexcept {
  const double t = wallSeconds - person_.startDelay;
  return t <= 0.0 ? 0.0 : person_.warp(t);
}

PoseParams Performance::poseAt(double seconds) const noexcept {
  const double tau = performanceSeconds(seconds);
  PoseParams p = scaledAbout(clip_.at(tau), clip_.startPose(), person_.amplitude);
  p = plus(p, person_.posture);
  const auto phase = static_cast<double>(person_.seed % 1000) * 0.01;
  p.shiftX += person_.swayAmp * static_cast<float>(std::sin(2.0 * std::numbers::pi * seconds / 5.3 + phase));
  p.shiftZ += 0.5f * person_.swayAmp * static_cast<float>(std::sin(2.0 * std::numbers::pi * seconds / 7.1 + 2.0 * phase));
  return p;
}

std::array<Vec3, kJointCount> Performance::jointsAt(double seconds) const noexcept {
  return poseJoints(poseAt(seconds), dims_);
}

double Performance::cycleWallSeconds() const {
  return person_.startDelay + clip_.cycleSeconds() / person_.tempo;
}

}  // namespace tandem::virt
