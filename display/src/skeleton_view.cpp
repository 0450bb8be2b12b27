#include "display/skeleton_view.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <span>

#include "display/renderer.hpp"

namespace tandem::display {
namespace {

constexpr float radians(float deg) { return deg * std::numbers::pi_v<float> / 180.0f; }

// Thicknesses in metres, the front view's at its scale (layout.cpp's limbRadius): the limbs read
// from 3 m at the distance of the stage's centre, thinner behind it and thicker in front.
constexpr float kLimbRadiusM = 0.045f;
constexpr float kJointRadiusM = 1.3f * kLimbRadiusM;
constexpr float kHeadRadiusM = 0.11f;
constexpr float kBorderM = 0.01f;
constexpr float kShadowRadiusM = 0.8f * kLimbRadiusM;
constexpr float kGridStepM = 0.25f;
constexpr float kGridLineM = 0.006f;

// The stage's box about the body frame's origin, as fractions of the stature: the body standing,
// with room for the head, a lean and a step (the floor grid spans it). The arms are framed apart,
// as the sphere they reach (stageCamera()).
constexpr float kHalfWidth = 0.36f, kHeight = 1.12f, kFront = 0.24f, kBack = 0.12f;
// The eye's distance from the stage's centre: the perspective changes a limb's thickness by about
// 10% for every 0.3 m it comes nearer, enough to read depth, not enough to distort the figure.
constexpr float kEyeDistance = 1.9f;
// Ankle height and the head above its joint (Drillis and Contini: 0.039 and 0.065 of the stature
// at 1.75 m, the head's disc drawn at kHeadRadiusM): 0.18 m together.
constexpr float kAnkleHeightM = 0.07f;
constexpr float kHeadAboveJointM = 0.11f;
// The segments as fractions of the stature where the skeleton does not show them (Drillis and
// Contini): shoulder to hand, and the shoulder's offset from the body's middle.
constexpr float kArmReachOfStature = 0.392f;
constexpr float kShoulderHalfWidthOfStature = 0.115f;

float length(const Skeleton& s, Joint a, Joint b) { return (s[index(a)] - s[index(b)]).norm(); }

bool seen(const Skeleton& s, Joint j) { return s.state[index(j)] != TrackingState::NotTracked; }

bool allSeen(const Skeleton& s, std::initializer_list<Joint> joints) {
  for (Joint j : joints)
    if (!seen(s, j) || !std::isfinite(s[index(j)].squaredNorm())) return false;
  return true;
}

// Hips to the top of the head and down to the floor, from bone lengths: the same in a squat as
// standing.
struct Bones {
  float stature = 0, shoulderY = 0, shoulderHalfWidth = 0, armReach = 0;  // 0: not seen
};

Bones bonesOf(const Skeleton& s) {
  Bones b;
  if (!allSeen(s, {Joint::HipCenter, Joint::Spine, Joint::ShoulderCenter, Joint::Head, Joint::HipLeft,
                   Joint::KneeLeft, Joint::AnkleLeft, Joint::HipRight, Joint::KneeRight, Joint::AnkleRight}))
    return b;
  const float legs = (length(s, Joint::HipLeft, Joint::KneeLeft) + length(s, Joint::KneeLeft, Joint::AnkleLeft) +
                      length(s, Joint::HipRight, Joint::KneeRight) +
                      length(s, Joint::KneeRight, Joint::AnkleRight)) / 2;
  const float toShoulders = length(s, Joint::HipCenter, Joint::Spine) + length(s, Joint::Spine, Joint::ShoulderCenter);
  b.stature = legs + toShoulders + length(s, Joint::ShoulderCenter, Joint::Head) + kAnkleHeightM + kHeadAboveJointM;
  // The arms' pivot at ShoulderCenter's height (the shoulder joints lie a little below it).
  b.shoulderY = kAnkleHeightM + legs + toShoulders;
  // The longer arm, and the wider shoulder: the box must hold either side.
  const auto arm = [&](Joint sh, Joint el, Joint wr, Joint hd) {
    if (!allSeen(s, {Joint::ShoulderCenter, sh, el, wr, hd})) return 0.0f;
    b.shoulderHalfWidth = std::max(b.shoulderHalfWidth, length(s, Joint::ShoulderCenter, sh));
    return length(s, sh, el) + length(s, el, wr) + length(s, wr, hd);
  };
  b.armReach = std::max(arm(Joint::ShoulderLeft, Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft),
                        arm(Joint::ShoulderRight, Joint::ElbowRight, Joint::WristRight, Joint::HandRight));
  return b;
}

float lowestFoot(const Skeleton& s) {
  float y = std::numeric_limits<float>::max();
  for (Joint j : {Joint::AnkleLeft, Joint::FootLeft, Joint::AnkleRight, Joint::FootRight}) {
    if (seen(s, j) && std::isfinite(s[index(j)].y())) y = std::min(y, s[index(j)].y());
  }
  return y;
}

// The sphere the hands reach: about ShoulderCenter standing, from shoulder to hand and the hand's
// drawn ball beyond, through the shoulder's offset from the middle.
struct Reach {
  Vec3 centre;
  float radius;
};

Reach reachOf(const Stage& st) {
  return {Vec3(0, st.floorY + st.shoulderY, 0),
          st.shoulderHalfWidth + st.armReach + kJointRadiusM + kBorderM};
}

// Points whose hull holds the sphere: 16 directions about the vertical at 9 heights and the
// poles, pushed out by 1/cos^2(11.25 degrees) (half the azimuths' step, more than half the
// heights') so that the hull of the samples contains it.
constexpr int kAzimuths = 16, kElevations = 9;
constexpr std::size_t kSpherePoints = kAzimuths * kElevations + 2;

void sphereHull(const Reach& r, std::span<Vec3, kSpherePoints> out) {
  const float step = std::numbers::pi_v<float> / kAzimuths;  // half the azimuth's step
  const float grown = r.radius / (std::cos(step) * std::cos(step));
  std::size_t n = 0;
  for (int e = 0; e < kElevations; ++e) {
    const float el = radians(-80.0f + 20.0f * static_cast<float>(e));
    for (int a = 0; a < kAzimuths; ++a) {
      const float az = 2.0f * step * static_cast<float>(a);
      out[n++] = r.centre + grown * Vec3(std::cos(el) * std::cos(az), std::sin(el), std::cos(el) * std::sin(az));
    }
  }
  out[n++] = r.centre + Vec3(0, grown, 0);
  out[n++] = r.centre - Vec3(0, grown, 0);
}

float radiusPx(float metres, float pxPerMetre) { return std::max(1.5f, metres * pxPerMetre); }

// Limbs and joints in painter's order, farthest first.
struct Part {
  float depth;
  std::uint8_t joint;  // the joint, or the limb's child joint
  bool isLimb;
};

}  // namespace

Camera Camera::looking(const Vec3& target, float yawDeg, float pitchDeg, float distance) noexcept {
  const float sy = std::sin(radians(yawDeg)), cy = std::cos(radians(yawDeg));
  const float sp = std::sin(radians(pitchDeg)), cp = std::cos(radians(pitchDeg));
  Camera c;
  // Straight in front (yaw 0) the eye is at -z looking along +z; screen right is body +x (the
  // mirror), up is up.
  c.forward_ = Vec3(sy * cp, -sp, cy * cp);
  c.right_ = Vec3(cy, 0, -sy);
  c.up_ = c.forward_.cross(c.right_);
  c.eye_ = target - distance * c.forward_;
  return c;
}

ViewPoint Camera::project(const Vec3& p) const noexcept {
  const Vec3 q = p - eye_;
  const float depth = std::max(q.dot(forward_), 1e-3f);
  const float x = q.dot(right_) / depth, y = q.dot(up_) / depth;
  return {{centre_.x + focal_ * x, centre_.y - focal_ * y}, depth, focal_ / depth};
}

void Camera::fit(std::span<const Vec3> points, Rect box) noexcept {
  focal_ = 1;
  centre_ = {};
  float x0 = std::numeric_limits<float>::max(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const Vec3& p : points) {
    const Point q = project(p).px;
    x0 = std::min(x0, q.x);
    x1 = std::max(x1, q.x);
    y0 = std::min(y0, q.y);
    y1 = std::max(y1, q.y);
  }
  if (!(x1 > x0) || !(y1 > y0)) return;
  focal_ = std::min(box.w / (x1 - x0), box.h / (y1 - y0));
  const Point c = box.centre();
  centre_ = {c.x - focal_ * (x0 + x1) / 2, c.y - focal_ * (y0 + y1) / 2};
}

Stage stageOf(const Skeleton& user, const Skeleton* expert) noexcept {
  Stage st;
  Bones b = bonesOf(user);
  if (expert != nullptr) {
    const Bones e = bonesOf(*expert);
    b = {std::max(b.stature, e.stature), std::max(b.shoulderY, e.shoulderY),
         std::max(b.shoulderHalfWidth, e.shoulderHalfWidth), std::max(b.armReach, e.armReach)};
  }
  st.stature = std::isfinite(b.stature) && b.stature > 0 ? std::clamp(b.stature, 1.0f, 2.3f) : 1.75f;
  // Bones a tracker got wrong are held to the proportions of people 1.0-2.3 m tall.
  const auto plausible = [&](float v, float ofStature) {
    return std::isfinite(v) && v > 0 ? std::min(v, 1.25f * ofStature * st.stature) : ofStature * st.stature;
  };
  st.shoulderY = plausible(b.shoulderY, 0.82f);
  st.shoulderHalfWidth = plausible(b.shoulderHalfWidth, kShoulderHalfWidthOfStature);
  st.armReach = plausible(b.armReach, kArmReachOfStature);
  float floor = lowestFoot(user);
  if (expert != nullptr) floor = std::min(floor, lowestFoot(*expert));
  // Where no foot is seen: the hips stand at about 53% of the stature.
  if (floor == std::numeric_limits<float>::max()) {
    const float hip = user[kRootJoint].y();
    floor = std::isfinite(hip) ? hip - 0.53f * st.stature : -0.53f * st.stature;
  }
  st.floorY = floor - 0.02f;  // the Foot joint lies a little above the sole
  return st;
}

Camera stageCamera(const Stage& stage, Rect box, float yawDeg, float pitchDeg) noexcept {
  const float s = stage.stature;
  const float x = kHalfWidth * s, y0 = stage.floorY, y1 = stage.floorY + kHeight * s;
  const float zf = -kFront * s, zb = kBack * s;
  // The body's box and the arms' sphere together: no pose the bones allow leaves the frame.
  std::array<Vec3, 8 + kSpherePoints> points = {Vec3(-x, y0, zf), Vec3(x, y0, zf), Vec3(-x, y1, zf), Vec3(x, y1, zf),
                                                Vec3(-x, y0, zb), Vec3(x, y0, zb), Vec3(-x, y1, zb), Vec3(x, y1, zb)};
  const Reach reach = reachOf(stage);
  sphereHull(reach, std::span<Vec3, kSpherePoints>(points.data() + 8, kSpherePoints));
  const float top = std::max(y1, reach.centre.y() + reach.radius);
  const Vec3 target(0, (y0 + top) / 2, (zf + zb) / 2);
  Camera c = Camera::looking(target, yawDeg, pitchDeg, kEyeDistance * s);
  c.fit(points, box);
  return c;
}

Rect figureBounds(const Camera& camera, const Skeleton& s) noexcept {
  float x0 = std::numeric_limits<float>::max(), x1 = -x0, y0 = x0, y1 = -x0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (!std::isfinite(s[j].squaredNorm())) continue;
    const ViewPoint p = camera.project(s[j]);
    // drawFigure()'s ball and its outline; a limb is thinner than the balls at its ends.
    const float r = radiusPx(j == index(Joint::Head) ? kHeadRadiusM : kJointRadiusM, p.pxPerMetre) +
                    std::max(2.0f, kBorderM * p.pxPerMetre);
    x0 = std::min(x0, p.px.x - r);
    x1 = std::max(x1, p.px.x + r);
    y0 = std::min(y0, p.px.y - r);
    y1 = std::max(y1, p.px.y + r);
  }
  if (!(x1 >= x0)) return {};
  return {x0, y0, x1 - x0, y1 - y0};
}

void drawFloor(Renderer& r, const Camera& camera, const Stage& stage, Rgba lineColour) noexcept {
  // The stage's floor, edge to edge, in cells of about kGridStepM.
  const float s = stage.stature, y = stage.floorY;
  const float x0 = -kHalfWidth * s, x1 = kHalfWidth * s, z0 = -kFront * s, z1 = kBack * s;
  const auto cells = [](float span) { return std::max(1, static_cast<int>(std::lround(span / kGridStepM))); };
  const int nx = cells(x1 - x0), nz = cells(z1 - z0);
  const auto line = [&](const Vec3& a, const Vec3& b) {
    const ViewPoint pa = camera.project(a), pb = camera.project(b);
    r.capsule(pa.px, pb.px, std::max(0.75f, kGridLineM * (pa.pxPerMetre + pb.pxPerMetre) / 2), lineColour);
  };
  for (int i = 0; i <= nx; ++i) {
    const float x = x0 + (x1 - x0) * static_cast<float>(i) / static_cast<float>(nx);
    line({x, y, z0}, {x, y, z1});
  }
  for (int k = 0; k <= nz; ++k) {
    const float z = z0 + (z1 - z0) * static_cast<float>(k) / static_cast<float>(nz);
    line({x0, y, z}, {x1, y, z});
  }
}

void drawShadow(Renderer& r, const Camera& camera, const Stage& stage, const Skeleton& s,
                Rgba colour) noexcept {
  const auto onFloor = [&](std::size_t j) {
    return camera.project(Vec3(s[j].x(), stage.floorY, s[j].z()));
  };
  for (std::size_t k = 0; k < kLimbCount; ++k) {
    const ViewPoint a = onFloor(limbParent(k)), b = onFloor(limbChild(k));
    r.capsule(a.px, b.px, radiusPx(kShadowRadiusM, (a.pxPerMetre + b.pxPerMetre) / 2), colour);
  }
}

void drawFigure(Renderer& r, const Camera& camera, const Skeleton& s, const FigureStyle& style) noexcept {
  std::array<ViewPoint, kJointCount> p{};
  for (std::size_t j = 0; j < kJointCount; ++j) p[j] = camera.project(s[j]);
  const auto jointRadius = [&](std::size_t j) {
    return radiusPx(j == index(Joint::Head) ? kHeadRadiusM : kJointRadiusM, p[j].pxPerMetre);
  };
  const auto limbRadius = [&](std::size_t k) {
    return radiusPx(kLimbRadiusM, (p[limbParent(k)].pxPerMetre + p[limbChild(k)].pxPerMetre) / 2);
  };
  const auto colourOf = [&](std::size_t joint) {
    return joint == kRootJoint ? style.rootColour : style.limbColour[joint - 1];
  };
  // The outline around the whole figure first, so that it never cuts across a nearer limb.
  if (style.outline) {
    for (std::size_t k = 0; k < kLimbCount; ++k) {
      const float b = std::max(2.0f, kBorderM * p[limbChild(k)].pxPerMetre);
      r.capsule(p[limbParent(k)].px, p[limbChild(k)].px, limbRadius(k) + b, style.outlineColour);
    }
    for (std::size_t j = 0; j < kJointCount; ++j) {
      r.disc(p[j].px, jointRadius(j) + std::max(2.0f, kBorderM * p[j].pxPerMetre), style.outlineColour);
    }
  }
  // A limb lies at its middle's depth, a joint at its own; a joint without a finite position
  // (drawn nowhere) at the eye, so that the order stays a strict one.
  const auto finite = [](float d) { return std::isfinite(d) ? d : 0.0f; };
  std::array<Part, kLimbCount + kJointCount> parts{};
  std::size_t n = 0;
  for (std::size_t k = 0; k < kLimbCount; ++k) {
    parts[n++] = {finite((p[limbParent(k)].depth + p[limbChild(k)].depth) / 2),
                  static_cast<std::uint8_t>(limbChild(k)), true};
  }
  for (std::size_t j = 0; j < kJointCount; ++j) parts[n++] = {finite(p[j].depth), static_cast<std::uint8_t>(j), false};
  std::sort(parts.begin(), parts.end(), [](const Part& a, const Part& b) { return a.depth > b.depth; });
  for (const Part& part : parts) {
    const std::size_t j = part.joint;
    if (part.isLimb) {
      const std::size_t k = j - 1;
      r.tube(p[limbParent(k)].px, p[j].px, limbRadius(k), colourOf(j));
    } else {
      r.ball(p[j].px, jointRadius(j), colourOf(j));
    }
  }
}

}  // namespace tandem::display
