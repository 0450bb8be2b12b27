#pragma once
// The body tracker's internal shapes and constants, shared by its rooms (model_fit.cpp,
// limb_search.cpp, limb_lengths.cpp, body_tracker.cpp): not part of the interface.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include <Eigen/Eigenvalues>

#include "core/skeleton.hpp"
#include "core/tracking/body_model.hpp"

namespace tandem::tracking::detail {

using J = Joint;
constexpr std::size_t idx(J j) {
  return static_cast<std::size_t>(j);
}

// The mean of the visible half of a cylinder's surface, sampled evenly across the image, lies
// (pi / 4) r in front of its axis: the axis is that far behind the points along the view ray.
constexpr float kFrontHalfMean = 0.785398f;
// A sphere's visible hemisphere sampled evenly across the image (uniformly over its disc): the
// mean of sqrt(r^2 - rho^2) over the disc is 2 r / 3.
constexpr float kSphereFrontMean = 0.666667f;
constexpr std::size_t kMinTorsoPoints = 24;
constexpr float kMaxFoldCos = -0.866f;  // cos 150 degrees: the most a knee or elbow folds
// cos 125 degrees: a thigh rises at most 125 degrees from hanging (hip flexion, knee bent:
// Kapandji 120-140); beyond it the fit has flipped the thigh up into the torso.
constexpr float kMinThighDown = -0.574f;

// The body parts each joint belongs to (for "the sensor sees that body part").
constexpr std::uint32_t bit(Part p) {
  return 1u << static_cast<unsigned>(p);
}
constexpr std::array<std::uint32_t, kJointCount> kJointParts = {
    bit(Part::Torso),
    bit(Part::Torso),
    bit(Part::Torso) | bit(Part::Head),
    bit(Part::Head),
    bit(Part::Torso) | bit(Part::UpperArmL),
    bit(Part::UpperArmL) | bit(Part::ForearmL),
    bit(Part::ForearmL),
    bit(Part::ForearmL),
    bit(Part::Torso) | bit(Part::UpperArmR),
    bit(Part::UpperArmR) | bit(Part::ForearmR),
    bit(Part::ForearmR),
    bit(Part::ForearmR),
    bit(Part::Torso) | bit(Part::ThighL),
    bit(Part::ThighL) | bit(Part::ShinL),
    bit(Part::ShinL) | bit(Part::FootL),
    bit(Part::FootL),
    bit(Part::Torso) | bit(Part::ThighR),
    bit(Part::ThighR) | bit(Part::ShinR),
    bit(Part::ShinR) | bit(Part::FootR),
    bit(Part::FootR),
};

// The legs' parts, which meet at the knee and the ankle: there the depth cannot tell the two
// overlapping surfaces apart (visibility.hpp, overlapMask). Not the arms': a forearm folded onto
// the upper arm lies less than the depth margin in front of it, and that test must stay
// (doc/tuning.md).
constexpr std::uint32_t kLegOverlap = bit(Part::ThighL) | bit(Part::ShinL) | bit(Part::FootL) |
                                      bit(Part::ThighR) | bit(Part::ShinR) | bit(Part::FootR);

// Each limb's joints from its root to its tip, and its parts from the root: a part's joints past
// its root (first: the index of the first of them) lie beyond it. The forearm's capsule runs to
// the hand joint, so the wrist lies on it (an arm has two parts, its last one given twice).
struct LimbParts {
  std::array<J, 4> joints;
  std::array<Part, 3> parts;
  std::array<std::size_t, 3> first;
};
constexpr std::array<LimbParts, 4> kLimbParts = {{
    {{J::ShoulderLeft, J::ElbowLeft, J::WristLeft, J::HandLeft},
     {Part::UpperArmL, Part::ForearmL, Part::ForearmL},
     {1, 2, 2}},
    {{J::ShoulderRight, J::ElbowRight, J::WristRight, J::HandRight},
     {Part::UpperArmR, Part::ForearmR, Part::ForearmR},
     {1, 2, 2}},
    {{J::HipLeft, J::KneeLeft, J::AnkleLeft, J::FootLeft},
     {Part::ThighL, Part::ShinL, Part::FootL},
     {1, 2, 3}},
    {{J::HipRight, J::KneeRight, J::AnkleRight, J::FootRight},
     {Part::ThighR, Part::ShinR, Part::FootR},
     {1, 2, 3}},
}};

// Principal direction of points q seen from o: the top eigenvector of sum (q - o)(q - o)^T,
// pointing towards the points.
inline bool directionFrom(const Vec3& o, const Mat3& scatter, const Vec3& sum, Vec3& dir) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter);
  Vec3 d = eig.eigenvectors().col(2);
  if (!d.allFinite()) return false;
  if (d.dot(sum) < 0) d = -d;
  (void)o;
  dir = d.normalized();
  return true;
}

inline Vec3 orthogonalised(const Vec3& v, const Vec3& axis) {
  Vec3 w = v - axis * axis.dot(v);
  const float n = w.norm();
  return n > 1e-6f ? Vec3(w / n) : Vec3(axis.unitOrthogonal());
}

// The parts' distance functions on plain floats, shared by partDistance() and assign()'s loops over
// all points (which the compiler vectorises): the same operations in the same order as the Eigen
// expressions they stand for (Eigen sums a 3-vector's dot product as x + (y + z)), so a point gets
// the same distance either way, bit for bit.
inline float dot3(float ax, float ay, float az, float bx, float by, float bz) {
  return ax * bx + (ay * by + az * bz);
}

// c ? a : b on the bits: both values are computed on every lane and one is kept. (A plain select
// lets the compiler move a value's arithmetic under the condition, which then keeps the loop from
// vectorising.)
inline float pick(bool c, float a, float b) {
  const std::uint32_t m = 0u - static_cast<std::uint32_t>(c);
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & m) |
                              (std::bit_cast<std::uint32_t>(b) & ~m));
}

// The torso: an elliptic cylinder from base along up, half-axes hw (left) and hd (forward).
struct TorsoShape {
  float bx, by, bz, ux, uy, uz, lx, ly, lz, fx, fy, fz, len, hw, hd, lean;
};
// The torso's front surface as the fit draws it (torsoShape): from its base hipDrop under
// HipCenter along up, half its depth in front of the axis, leaned forward by torsoLean per metre up
// to the torso's top (the chest over the belly). Where the arms' points in front of it are sought.
struct TorsoFront {
  TorsoFront(const Vec3& hipCentre, const Vec3& bodyUp, const Vec3& bodyFwd, const BodyModel& m)
      : base(hipCentre - bodyUp * m.hipDrop),
        up(bodyUp),
        fwd(bodyFwd),
        lean(m.torsoLean),
        halfDepth(m.torsoHalfDepth),
        length(m.partLength(Part::Torso)) {}
  // How high p lies above the torso's base.
  float along(const Vec3& p) const { return (p - base).dot(up); }
  // How far p stands out in front of the surface, p lying `height` above the base (above the
  // torso's top the chest's lean holds).
  float standOut(const Vec3& p, float height) const {
    return (p - base).dot(fwd) - lean * std::min(height, length) - halfDepth;
  }
  Vec3 base, up, fwd;
  float lean, halfDepth, length;
};

// A capsule: the segment a + t ab (t in [0, 1]) and its radius.
struct CapsuleShape {
  float ax, ay, az, abx, aby, abz, len2, r;
};
struct SphereShape {
  float cx, cy, cz, r;
};

inline TorsoShape torsoShape(const Vec3& hipCentre, const Vec3& up, const Vec3& left,
                             const Vec3& fwd, const BodyModel& m) {
  const Vec3 base = hipCentre - up * m.hipDrop;
  return {base.x(),
          base.y(),
          base.z(),
          up.x(),
          up.y(),
          up.z(),
          left.x(),
          left.y(),
          left.z(),
          fwd.x(),
          fwd.y(),
          fwd.z(),
          m.partLength(Part::Torso),
          m.torsoHalfWidth,
          m.torsoHalfDepth,
          m.torsoLean};
}

inline CapsuleShape capsuleShape(const Vec3& a, const Vec3& b, float r) {
  const Vec3 ab = b - a;
  return {a.x(), a.y(), a.z(), ab.x(), ab.y(), ab.z(), ab.squaredNorm(), r};
}

// Distance to the elliptic cylinder's surface: radially, the point's distance from the axis less
// the ellipse's radius in its direction; beyond the ends, the distance past them.
inline float torsoDistance(const TorsoShape& s, float x, float y, float z) {
  const float qx = x - s.bx, qy = y - s.by, qz = z - s.bz;
  const float along = dot3(qx, qy, qz, s.ux, s.uy, s.uz);
  const float over = std::max(std::max(0.0f, -along), along - s.len);
  // The cross-section's centre at this height (BodyModel::torsoLean), within the torso's ends.
  const float a = std::min(std::max(along, 0.0f), s.len);
  const float l = dot3(qx, qy, qz, s.lx, s.ly, s.lz),
              f = dot3(qx, qy, qz, s.fx, s.fy, s.fz) - s.lean * a;
  const float rp = std::sqrt(l * l + f * f);
  const float el = l / s.hw, ef = f / s.hd;
  const float rho = std::sqrt(el * el + ef * ef);
  const bool off = rho > 1e-6f;  // off the axis (on it, the division is by 1 and not kept)
  const float radial = pick(off, rp - rp / pick(off, rho, 1.0f), s.hd);
  return std::sqrt(radial * radial + over * over);
}

inline float capsuleDistance(const CapsuleShape& c, float x, float y, float z) {
  const float px = x - c.ax, py = y - c.ay, pz = z - c.az;
  const bool line = c.len2 > 1e-9f;
  const float along = dot3(px, py, pz, c.abx, c.aby, c.abz) / pick(line, c.len2, 1.0f);
  const float low = along < 0.0f ? 0.0f : along;  // std::clamp(along, 0, 1)
  const float t = pick(line, 1.0f < low ? 1.0f : low, 0.0f);
  const float dx = x - (c.ax + t * c.abx), dy = y - (c.ay + t * c.aby), dz = z - (c.az + t * c.abz);
  return std::fabs(std::sqrt(dot3(dx, dy, dz, dx, dy, dz)) - c.r);
}

inline float sphereDistance(const SphereShape& s, float x, float y, float z) {
  const float dx = x - s.cx, dy = y - s.cy, dz = z - s.cz;
  return std::fabs(std::sqrt(dot3(dx, dy, dz, dx, dy, dz)) - s.r);
}

// Per point, the nearest part so far (parts taken in order, a later one only when strictly nearer):
// this part's distances, then the nearer points' part, then their distance, in three loops, each
// of which the compiler vectorises (not when one loop selects two values on one condition).
template <class Distance>
void keepNearest(const Distance& distance, const float* __restrict x, const float* __restrict y,
                 const float* __restrict z, float* __restrict d, float* __restrict best,
                 std::int8_t* __restrict part, std::size_t n, std::int8_t k) {
  for (std::size_t i = 0; i < n; ++i) d[i] = distance(x[i], y[i], z[i]);
  for (std::size_t i = 0; i < n; ++i) part[i] = d[i] < best[i] ? k : part[i];
  for (std::size_t i = 0; i < n; ++i) best[i] = d[i] < best[i] ? d[i] : best[i];
}

}  // namespace tandem::tracking::detail
