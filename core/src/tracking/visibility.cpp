#include "core/tracking/visibility.hpp"

#include <algorithm>
#include <cmath>

#include "core/tracking/segmentation.hpp"

namespace tandem::tracking {

namespace {

constexpr float kFar = 1e9f;
constexpr float kNearestZ = 0.1f;  // parts closer than this to the sensor are not drawn

// A grid coordinate (a finite float) clamped into 0..size-1 before it becomes an int.
int gridIndex(float c, int size) {
  return static_cast<int>(std::clamp(c, 0.0f, static_cast<float>(size - 1)));
}

// First hit of the ray t * d (unit d, from the optical centre) with a sphere; < 0 when missed.
float hitSphere(const Vec3& d, const Vec3& c, float r) {
  const float b = d.dot(c), h = b * b - (c.squaredNorm() - r * r);
  return h > 0 ? b - std::sqrt(h) : -1.0f;
}

// First hit with a capsule (the segment a-b swept by r): the infinite cylinder around a-b, taken
// where the hit lies between the ends, else the end sphere on that side.
float hitCapsule(const Vec3& d, const Vec3& a, const Vec3& b, float r) {
  const Vec3 ba = b - a, oa = -a;
  const float baba = ba.dot(ba), bard = ba.dot(d), baoa = ba.dot(oa);
  const float qa = baba - bard * bard;
  if (baba < 1e-10f || qa < 1e-9f * baba)  // a sphere, or seen along its axis
    return hitSphere(d, a.z() < b.z() ? a : b, r);
  const float qb = baba * d.dot(oa) - baoa * bard;
  const float qc = baba * oa.dot(oa) - baoa * baoa - r * r * baba;
  const float h = qb * qb - qa * qc;
  if (h < 0) return -1;  // the capsule lies inside the cylinder: missed
  const float t = (-qb - std::sqrt(h)) / qa;
  const float y = baoa + t * bard;
  if (y > 0 && y < baba) return t;
  return hitSphere(d, y <= 0 ? a : b, r);
}

}  // namespace

void ModelDepth::configure(const Intrinsics& in, int stride, int gridWidth, int gridHeight) {
  in_ = in;
  stride_ = std::max(1, stride);
  gw_ = gridWidth;
  gh_ = gridHeight;
  const auto n = static_cast<std::size_t>(gw_) * static_cast<std::size_t>(gh_);
  front_.assign(n, kNone);
  back_.assign(n, kNone);
  z1_.assign(n, kFar);
  z2_.assign(n, kFar);
  dirty_ = {0, 0, gw_ - 1, gh_ - 1};
  clear();
}

void ModelDepth::clear() noexcept {
  for (int y = dirty_.y0; y <= dirty_.y1; ++y) {
    const auto row = static_cast<std::size_t>(y) * static_cast<std::size_t>(gw_);
    for (int x = dirty_.x0; x <= dirty_.x1; ++x) {
      const std::size_t c = row + static_cast<std::size_t>(x);
      front_[c] = back_[c] = kNone;
      z1_[c] = z2_[c] = kFar;
    }
  }
  dirty_ = {gw_, gh_, -1, -1};
}

Vec3 ModelDepth::ray(int gx, int gy) const noexcept {
  const float u = static_cast<float>(gx * stride_), v = static_cast<float>(gy * stride_);
  return Vec3((u - in_.cx) / in_.fx, (v - in_.cy) / in_.fy, 1.0f).normalized();
}

bool ModelDepth::boxOf(const Vec3& a, const Vec3& b, float r, Box& box) noexcept {
  if (a.z() - r < kNearestZ || b.z() - r < kNearestZ) return false;
  const float s = static_cast<float>(stride_);
  // Both ends' projections, widened by the radius at the nearer end's depth.
  const float zn = std::min(a.z(), b.z()) - r;
  const float pu = r * in_.fx / zn, pv = r * in_.fy / zn;
  const float ua = in_.fx * a.x() / a.z() + in_.cx, va = in_.fy * a.y() / a.z() + in_.cy;
  const float ub = in_.fx * b.x() / b.z() + in_.cx, vb = in_.fy * b.y() / b.z() + in_.cy;
  const float u0 = (std::min(ua, ub) - pu) / s, u1 = (std::max(ua, ub) + pu) / s;
  const float v0 = (std::min(va, vb) - pv) / s, v1 = (std::max(va, vb) + pv) / s;
  // Also false for a non-finite projection (every comparison with NaN fails).
  if (!(u1 >= 0 && v1 >= 0 && u0 < static_cast<float>(gw_) && v0 < static_cast<float>(gh_)))
    return false;
  // Clamped to the grid as floats: a far-off projection does not fit an int.
  box.x0 = gridIndex(std::floor(u0), gw_);
  box.y0 = gridIndex(std::floor(v0), gh_);
  box.x1 = gridIndex(std::ceil(u1), gw_);
  box.y1 = gridIndex(std::ceil(v1), gh_);
  dirty_.x0 = std::min(dirty_.x0, box.x0);
  dirty_.y0 = std::min(dirty_.y0, box.y0);
  dirty_.x1 = std::max(dirty_.x1, box.x1);
  dirty_.y1 = std::max(dirty_.y1, box.y1);
  return true;
}

void ModelDepth::put(std::size_t cell, std::int8_t part, float z) noexcept {
  // Each part is drawn once, so the two layers always hold two different parts.
  if (z < z1_[cell]) {
    z2_[cell] = z1_[cell];
    back_[cell] = front_[cell];
    z1_[cell] = z;
    front_[cell] = part;
  } else if (z < z2_[cell]) {
    z2_[cell] = z;
    back_[cell] = part;
  }
}

void ModelDepth::addCapsule(std::int8_t part, const Vec3& a, const Vec3& b, float r) noexcept {
  Box box{};
  if (!boxOf(a, b, r, box)) return;
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const Vec3 d = ray(x, y);
      const float t = hitCapsule(d, a, b, r);
      if (t <= 0) continue;
      put(static_cast<std::size_t>(y) * static_cast<std::size_t>(gw_) + static_cast<std::size_t>(x),
          part, t * d.z());
    }
  }
}

void ModelDepth::addEllipticCylinder(std::int8_t part, const Vec3& base, const Vec3& axis,
                                     float len, const Vec3& axisA, float halfA, const Vec3& axisB,
                                     float halfB) noexcept {
  Box box{};
  const Vec3 top = base + axis * len;
  if (!boxOf(base, top, std::max(halfA, halfB), box)) return;
  // In the cylinder's frame scaled to a unit circle: (o + t d) . (A / a, B / b) on the circle.
  const Vec3 o = -base;
  const float oa = o.dot(axisA) / halfA, ob = o.dot(axisB) / halfB, oh = o.dot(axis);
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const Vec3 d = ray(x, y);
      const float da = d.dot(axisA) / halfA, db = d.dot(axisB) / halfB, dh = d.dot(axis);
      float t = -1;
      const float qa = da * da + db * db, qb = oa * da + ob * db, qc = oa * oa + ob * ob - 1;
      const float h = qb * qb - qa * qc;
      if (h >= 0 && qa > 1e-12f) {
        const float ts = (-qb - std::sqrt(h)) / qa;
        const float along = oh + ts * dh;
        if (along >= 0 && along <= len) t = ts;
      }
      if (t < 0 && std::fabs(dh) > 1e-6f) {
        // The ends: the nearer of the two planes whose hit lies inside the ellipse.
        for (const float at : {0.0f, len}) {
          const float tp = (at - oh) / dh;
          const float pa = oa + tp * da, pb = ob + tp * db;
          if (tp > 0 && pa * pa + pb * pb <= 1 && (t < 0 || tp < t)) t = tp;
        }
      }
      if (t <= 0) continue;
      put(static_cast<std::size_t>(y) * static_cast<std::size_t>(gw_) + static_cast<std::size_t>(x),
          part, t * d.z());
    }
  }
}

void ModelDepth::drawBody(const BodyModel& model, const std::array<Vec3, kJointCount>& joint,
                          const Vec3& up, const Vec3& left, const Vec3& fwd) noexcept {
  clear();
  auto at = [&](Joint j) { return joint[static_cast<std::size_t>(j)]; };
  auto part = [](Part p) { return static_cast<std::int8_t>(p); };
  addEllipticCylinder(part(Part::Torso), at(Joint::HipCenter) - up * model.hipDrop, up,
                      model.partLength(Part::Torso), left, model.torsoHalfWidth, fwd,
                      model.torsoHalfDepth);
  addCapsule(part(Part::Head), at(Joint::Head), at(Joint::Head), model.head);
  // Each limb segment's capsule on its axis (body_model.hpp), as the tracker fits it.
  for (std::size_t k = static_cast<std::size_t>(Part::Head) + 1; k < kPartCount; ++k) {
    const auto p = static_cast<Part>(k);
    addCapsule(part(p), at(kPartAxis[k].a), at(kPartAxis[k].b), model.partRadius(p));
  }
}

ModelDepth::Evidence ModelDepth::evidence(const Vec3& joint, float skin, std::uint32_t partMask,
                                          std::uint32_t overlapMask, const Segmenter& seg,
                                          int reach, const DepthAgreement& margin) const noexcept {
  Evidence ev;
  int gx = 0, gy = 0;
  if (!cellOf(joint, gx, gy)) return ev;  // outside the view: nothing of it is seen
  for (int y = std::max(0, gy - reach); y <= std::min(gh_ - 1, gy + reach); ++y) {
    for (int x = std::max(0, gx - reach); x <= std::min(gw_ - 1, gx + reach); ++x) {
      const std::size_t c =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(gw_) + static_cast<std::size_t>(x);
      const std::int8_t p = front_[c];
      const auto cell = static_cast<std::int32_t>(c);
      const Vec3& q = seg.point(cell);
      // A person's surface nearer than the joint's own skin covers the joint, whatever part the
      // model draws there (another limb, the joint's own part folded in front of it, as a raised
      // thigh before the hip): asked under the joint's own parts alone, a limb the model drew in
      // front would leave the cells around it to agree.
      if (q.z() > 0 && seg.isPerson(cell) && q.z() < joint.z() - skin - margin.cover(q.z())) {
        ++ev.covered;
        continue;
      }
      // Where the model draws another part (or none) in front, the cell says nothing for the
      // joint's own surface.
      if (p == kNone || (partMask & (1u << static_cast<unsigned>(p))) == 0) continue;
      if (q.z() <= 0 || !seg.isPerson(cell)) {
        // The model's part where the sensor sees no person: free space (unless both are the floor).
        if (!onTheFloor(x, y, c, q, seg, margin)) ++ev.disagree;
        continue;
      }
      const float tol = margin.at(q.z());
      const float front = std::fabs(q.z() - z1_[c]);
      // The part behind does not count where it is one of the joint's overlapping parts and its
      // surface lies within the margin of the front one: the shin and the foot at an ankle (the
      // thigh and the shin at a knee) overlap there, the depth cannot tell them apart and both
      // are the joint's.
      const std::int8_t b = back_[c];
      const bool own = b != kNone && (overlapMask & (1u << static_cast<unsigned>(b))) != 0;
      const float behind = own && z2_[c] - z1_[c] <= tol ? kFar : std::fabs(q.z() - z2_[c]);
      if (front <= tol && behind > front) {
        ++ev.agree;
      } else if (front > tol) {
        ++ev.disagree;
      }
    }
  }
  return ev;
}

bool ModelDepth::onTheFloor(int gx, int gy, std::size_t cell, const Vec3& measured,
                            const Segmenter& seg, const DepthAgreement& margin) const noexcept {
  // The sensor sees the floor there, and the model's surface there lies within the floor's band
  // that the segmentation cannot tell from the floor (a foot's sole, a capsule's underside): the
  // cell says nothing about the part.
  if (!seg.floorFound() || measured.z() <= 0) return false;
  const float limit = seg.footHeight();
  if (seg.heightAboveFloor(measured) > limit) return false;
  const Vec3 d = ray(gx, gy);
  const Vec3 surface = d * (z1_[cell] / d.z());
  return seg.heightAboveFloor(surface) <= limit + margin.at(surface.z());
}

bool ModelDepth::cellOf(const Vec3& p, int& gx, int& gy) const noexcept {
  if (!p.allFinite() || p.z() <= kNearestZ) return false;
  const float s = static_cast<float>(stride_);
  const float u = std::round((in_.fx * p.x() / p.z() + in_.cx) / s);
  const float v = std::round((in_.fy * p.y() / p.z() + in_.cy) / s);
  // Checked as floats before the conversion: a far-off or non-finite projection is outside.
  if (!(u >= 0 && v >= 0 && u < static_cast<float>(gw_) && v < static_cast<float>(gh_)))
    return false;
  gx = static_cast<int>(u);
  gy = static_cast<int>(v);
  return true;
}

bool ModelDepth::inView(const Vec3& p, int margin) const noexcept {
  int gx = 0, gy = 0;
  return cellOf(p, gx, gy) && gx >= margin && gy >= margin && gx < gw_ - margin &&
         gy < gh_ - margin;
}

void ModelDepth::partAgreement(const Segmenter& seg, const DepthAgreement& margin, int minCells,
                               std::array<float, kPartCount>& share) const noexcept {
  std::array<int, kPartCount> agree{}, all{};
  for (int y = dirty_.y0; y <= dirty_.y1; ++y) {
    for (int x = dirty_.x0; x <= dirty_.x1; ++x) {
      const std::size_t c =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(gw_) + static_cast<std::size_t>(x);
      const std::int8_t p = front_[c];
      if (p == kNone) continue;
      const auto k = static_cast<std::size_t>(p);
      const auto cell = static_cast<std::int32_t>(c);
      const Vec3& q = seg.point(cell);
      const bool person = q.z() > 0 && seg.isPerson(cell);
      if (!person && onTheFloor(x, y, c, q, seg, margin)) continue;
      ++all[k];
      if (person && std::fabs(q.z() - z1_[c]) <= margin.at(q.z())) ++agree[k];
    }
  }
  for (std::size_t k = 0; k < kPartCount; ++k)
    share[k] =
        all[k] >= minCells ? static_cast<float>(agree[k]) / static_cast<float>(all[k]) : 1.0f;
}

}  // namespace tandem::tracking
