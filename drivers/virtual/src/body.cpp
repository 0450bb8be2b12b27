#include "virtual_kinect/body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tandem::virt {

BodyDimensions dimensionsFor(const BodyShape& shape) {
  const float h = shape.stature;
  const float b = shape.breadth;
  BodyDimensions d;
  d.stature = h;
  d.breadth = b;
  d.hipHalfWidth = 0.052f * h * (0.6f + 0.4f * b);
  d.hipDrop = 0.03f * h;
  d.thigh = 0.245f * h;
  d.shin = 0.246f * h;
  d.ankleHeight = 0.039f * h;
  d.footLength = 0.09f * h;  // ankle to the Kinect's foot joint (mid forefoot)
  // HipCenter stands at leg + hipDrop = 0.56 h; ShoulderCenter at 0.818 h; head centre 0.93 h.
  d.spineLower = 0.10f * h;
  d.spineUpper = 0.158f * h;
  d.neckHead = 0.112f * h;
  d.shoulderHalfWidth = 0.105f * h * (0.7f + 0.3f * b);
  d.shoulderDrop = 0.012f * h;
  d.upperArm = 0.186f * h * shape.armScale;
  d.forearm = 0.146f * h * shape.armScale;
  d.hand = 0.055f * h * shape.armScale;
  return d;
}

namespace {

using J = Joint;

const Vec3& at(const std::array<Vec3, kJointCount>& j, J which) { return j[index(which)]; }

Vec3 orthoNormal(const Vec3& v, const Vec3& ref) {
  Vec3 o = v - ref * v.dot(ref);
  const float n = o.norm();
  return n > 1e-6f ? Vec3(o / n) : Vec3(ref.unitOrthogonal());
}

void addSphere(BodySurface& s, const Vec3& c, float r, BodyPart part) {
  if (s.sphereCount >= kMaxSpheres) return;
  s.spheres[s.sphereCount++] = {c, r, part};
}

// A tapered limb: spheres from a to b, radius ra -> rb plus a bulge at relative position bulgeAt,
// spaced at most 0.45 of the local radius so the union's ripple stays below ~2.5% of the radius
// (well under the sensor's quantisation step).
void addLimb(BodySurface& s, const Vec3& a, const Vec3& b, float ra, float rb, float bulge,
             float bulgeAt, BodyPart part) {
  const float len = (b - a).norm();
  const float rMin = std::max(std::min(ra, rb), 0.004f);
  const int n = std::clamp(static_cast<int>(std::ceil(len / (0.45f * rMin))) + 1, 2, 40);
  for (int i = 0; i < n; ++i) {
    const float t = static_cast<float>(i) / static_cast<float>(n - 1);
    const float d = (t - bulgeAt) / 0.5f;
    const float r = ra + (rb - ra) * t + bulge * std::max(0.0f, 1.0f - d * d);
    addSphere(s, a + (b - a) * t, r, part);
  }
}

void addEllipsoid(BodySurface& s, const Vec3& c, const Vec3& ax, const Vec3& ay, const Vec3& az,
                  const Vec3& radii, BodyPart part) {
  if (s.ellipsoidCount >= kMaxEllipsoids) return;
  Mat3 rt;
  rt.row(0) = ax / radii.x();
  rt.row(1) = ay / radii.y();
  rt.row(2) = az / radii.z();
  s.ellipsoids[s.ellipsoidCount++] = {c, rt, radii.maxCoeff(), part};
}

}  // namespace

void buildSurface(const std::array<Vec3, kJointCount>& j, const BodyShape& shape,
                  BodySurface& s) noexcept {
  s.sphereCount = 0;
  s.ellipsoidCount = 0;
  const float h = shape.stature;
  const float b = shape.breadth;

  // Torso frames from the joints: x towards the person's left, y up the spine, z forward.
  const Vec3 upLow = (at(j, J::Spine) - at(j, J::HipCenter)).normalized();
  const Vec3 upHigh = (at(j, J::ShoulderCenter) - at(j, J::Spine)).normalized();
  const Vec3 hipX = orthoNormal(at(j, J::HipLeft) - at(j, J::HipRight), upLow);
  const Vec3 chestX = orthoNormal(at(j, J::ShoulderLeft) - at(j, J::ShoulderRight), upHigh);
  const Vec3 hipZ = hipX.cross(upLow);
  const Vec3 chestZ = chestX.cross(upHigh);

  // Chest (ribcage and shoulder girth), abdomen, pelvis: three ellipsoids, not one.
  const Vec3 chestC = at(j, J::Spine) + (at(j, J::ShoulderCenter) - at(j, J::Spine)) * 0.5f +
                      chestZ * (0.004f * h);
  addEllipsoid(s, chestC, chestX, upHigh, chestZ, Vec3(0.097f * h * b, 0.098f * h, 0.062f * h * b),
               BodyPart::Chest);
  const Vec3 abdC = at(j, J::HipCenter) + (at(j, J::Spine) - at(j, J::HipCenter)) * 0.75f;
  const Vec3 abdX = orthoNormal(hipX + chestX, upLow);
  addEllipsoid(s, abdC, abdX, upLow, abdX.cross(upLow), Vec3(0.079f * h * b, 0.075f * h, 0.056f * h * b),
               BodyPart::Abdomen);
  const Vec3 pelC = at(j, J::HipCenter) - upLow * (0.018f * h) - hipZ * (0.006f * h);
  addEllipsoid(s, pelC, hipX, upLow, hipZ, Vec3(0.096f * h * b, 0.062f * h, 0.062f * h * b),
               BodyPart::Pelvis);

  // Head: an ellipsoid taller than wide, a little forward of the neck line; and the neck.
  const Vec3 neckDir = (at(j, J::Head) - at(j, J::ShoulderCenter)).normalized();
  const Vec3 headX = orthoNormal(chestX, neckDir);
  addEllipsoid(s, at(j, J::Head) + neckDir * (0.006f * h), headX, neckDir, headX.cross(neckDir),
               Vec3(0.046f * h, 0.064f * h, 0.056f * h), BodyPart::Head);
  addLimb(s, at(j, J::ShoulderCenter) - upHigh * (0.02f * h),
          at(j, J::Head) - neckDir * (0.045f * h), 0.03f * h * b, 0.024f * h, 0.0f, 0.5f,
          BodyPart::Neck);

  // Arms: shoulder caps, tapered upper arms with a biceps bulge, forearms bulging near the elbow,
  // hands as flat-ish short chains that reach past the hand joint.
  const float g = 0.75f + 0.25f * b;  // girth factor
  struct Side {
    J sh, el, wr, hd, hip, kn, an, ft;
    BodyPart ua, fa, hand, th, sn, foot;
  };
  const std::array<Side, 2> sides = {
      Side{J::ShoulderLeft, J::ElbowLeft, J::WristLeft, J::HandLeft, J::HipLeft, J::KneeLeft,
           J::AnkleLeft, J::FootLeft, BodyPart::UpperArmLeft, BodyPart::ForearmLeft,
           BodyPart::HandLeft, BodyPart::ThighLeft, BodyPart::ShinLeft, BodyPart::FootLeft},
      Side{J::ShoulderRight, J::ElbowRight, J::WristRight, J::HandRight, J::HipRight, J::KneeRight,
           J::AnkleRight, J::FootRight, BodyPart::UpperArmRight, BodyPart::ForearmRight,
           BodyPart::HandRight, BodyPart::ThighRight, BodyPart::ShinRight, BodyPart::FootRight},
  };
  for (const Side& sd : sides) {
    const Vec3& sh = at(j, sd.sh);
    const Vec3& el = at(j, sd.el);
    const Vec3& wr = at(j, sd.wr);
    const Vec3& hd = at(j, sd.hd);
    addSphere(s, sh + upHigh * (0.004f * h), 0.029f * h * g, sd.ua);  // deltoid
    addLimb(s, sh, el, 0.026f * h * g, 0.018f * h * g, 0.004f * h * g, 0.45f, sd.ua);
    addLimb(s, el, wr, 0.018f * h * g, 0.012f * h * g, 0.003f * h * g, 0.25f, sd.fa);
    const Vec3 handTip = hd + (hd - wr).normalized() * (0.03f * h * shape.armScale);
    addLimb(s, wr, handTip, 0.013f * h, 0.010f * h, 0.0015f * h, 0.4f, sd.hand);

    // Legs: thigh with a quadriceps bulge, shin with a calf bulge, foot from heel to toes.
    const Vec3& hip = at(j, sd.hip);
    const Vec3& kn = at(j, sd.kn);
    const Vec3& an = at(j, sd.an);
    const Vec3& ft = at(j, sd.ft);
    addLimb(s, hip, kn, 0.042f * h * g, 0.027f * h * g, 0.004f * h * g, 0.3f, sd.th);
    addLimb(s, kn, an, 0.026f * h * g, 0.017f * h * g, 0.006f * h * g, 0.3f, sd.sn);
    const Vec3 footFwd = orthoNormal(ft - an, upLow);
    const Vec3 footUp = upLow;
    const Vec3 heel = an - footUp * (0.018f * h) - footFwd * (0.025f * h);
    const Vec3 toes = ft + (ft - an) * 0.45f - footUp * (0.006f * h);
    addLimb(s, heel, toes, 0.019f * h, 0.013f * h, 0.002f * h, 0.4f, sd.foot);
  }
}

float jointDepthRadius(std::size_t joint, const BodyShape& shape) noexcept {
  const float h = shape.stature;
  const float b = shape.breadth;
  switch (static_cast<Joint>(joint)) {
    case Joint::HipCenter: return 0.100f * h * b;
    case Joint::Spine: return 0.090f * h * b;
    case Joint::ShoulderCenter: return 0.075f * h * b;
    case Joint::Head: return 0.065f * h;
    case Joint::ShoulderLeft: case Joint::ShoulderRight: return 0.045f * h * b;
    case Joint::ElbowLeft: case Joint::ElbowRight: return 0.022f * h * b;
    case Joint::WristLeft: case Joint::WristRight: return 0.016f * h;
    case Joint::HandLeft: case Joint::HandRight: return 0.016f * h;
    case Joint::HipLeft: case Joint::HipRight: return 0.070f * h * b;
    case Joint::KneeLeft: case Joint::KneeRight: return 0.030f * h * b;
    case Joint::AnkleLeft: case Joint::AnkleRight: return 0.024f * h;
    case Joint::FootLeft: case Joint::FootRight: return 0.022f * h;
  }
  return 0.05f * h;
}

}  // namespace tandem::virt
