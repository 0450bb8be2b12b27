#include "virtual_kinect/depth_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "noise.hpp"

namespace tandem::virt {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

using noise::mix64;

struct PixelRect {
  int u0, u1, v0, v1;
  bool empty() const { return u0 > u1 || v0 > v1; }
};

// Conservative screen rectangle of a sphere (c, r), c in front of the camera: the projection of
// its bounding box's corners.
PixelRect sphereRect(const Intrinsics& in, const Vec3& c, float r) {
  const float zn = c.z() - r, zf = c.z() + r;
  const float xl = c.x() - r, xr = c.x() + r, yt = c.y() - r, yb = c.y() + r;
  const float uMin = in.cx + in.fx * std::min(xl / zn, xl / zf);
  const float uMax = in.cx + in.fx * std::max(xr / zn, xr / zf);
  const float vMin = in.cy + in.fy * std::min(yt / zn, yt / zf);
  const float vMax = in.cy + in.fy * std::max(yb / zn, yb / zf);
  PixelRect p;
  p.u0 = std::max(0, static_cast<int>(std::floor(uMin)));
  p.u1 = std::min(in.width - 1, static_cast<int>(std::ceil(uMax)));
  p.v0 = std::max(0, static_cast<int>(std::floor(vMin)));
  p.v1 = std::min(in.height - 1, static_cast<int>(std::ceil(vMax)));
  return p;
}

}  // namespace

void DepthRenderer::configure(const Intrinsics& in, const SensorImperfections& imp,
                              std::uint64_t seed) {
  in_ = in;
  imp_ = imp;
  seed_ = mix64(seed + 0x51ED2701ull);
  table_ = rawToMmTable(imp.disparity);
  const auto n = static_cast<std::size_t>(in.width * in.height);
  rayX_.resize(static_cast<std::size_t>(in.width));
  rayY_.resize(static_cast<std::size_t>(in.height));
  for (int u = 0; u < in.width; ++u) rayX_[static_cast<std::size_t>(u)] = (static_cast<float>(u) - in.cx) / in.fx;
  for (int v = 0; v < in.height; ++v) rayY_[static_cast<std::size_t>(v)] = (static_cast<float>(v) - in.cy) / in.fy;
  z_.assign(n, kInf);
  zProj_.assign(n, kInf);
  part_.assign(n, BodyPart::None);
  raw_.assign(n, kRawNoReading);
  mm_.assign(n, 0);
}

template <bool kProjector>
void DepthRenderer::rasterise(const BodySurface& body, std::vector<float>& z, float originX) noexcept {
  const auto w = static_cast<std::size_t>(in_.width);
  for (std::size_t i = 0; i < body.sphereCount; ++i) {
    const SpherePrim& s = body.spheres[i];
    const Vec3 c(s.centre.x() - originX, s.centre.y(), s.centre.z());
    const float r = s.radius;
    if (c.z() - r < 0.05f) continue;
    const PixelRect rect = sphereRect(in_, c, r);
    if (rect.empty()) continue;
    const float cc = c.squaredNorm() - r * r;
    for (int v = rect.v0; v <= rect.v1; ++v) {
      const float dy = rayY_[static_cast<std::size_t>(v)];
      const float byz = dy * c.y() + c.z();
      const float dd0 = dy * dy + 1.0f;
      const std::size_t row = static_cast<std::size_t>(v) * w;
      for (int u = rect.u0; u <= rect.u1; ++u) {
        const float dx = rayX_[static_cast<std::size_t>(u)];
        const float b = dx * c.x() + byz;
        const float dd = dd0 + dx * dx;
        const float disc = b * b - dd * cc;
        if (disc <= 0.0f) continue;
        const float t = (b - std::sqrt(disc)) / dd;
        const std::size_t idx = row + static_cast<std::size_t>(u);
        if (t > 0.0f && t < z[idx]) {
          z[idx] = t;
          if constexpr (!kProjector) part_[idx] = s.part;
        }
      }
    }
  }
  for (std::size_t i = 0; i < body.ellipsoidCount; ++i) {
    const EllipsoidPrim& e = body.ellipsoids[i];
    const Vec3 c(e.centre.x() - originX, e.centre.y(), e.centre.z());
    if (c.z() - e.boundRadius < 0.05f) continue;
    const PixelRect rect = sphereRect(in_, c, e.boundRadius);
    if (rect.empty()) continue;
    const Vec3 o = -(e.toUnit * c);
    const float cc = o.squaredNorm() - 1.0f;
    const Vec3 ax = e.toUnit.col(0), ay = e.toUnit.col(1), az = e.toUnit.col(2);
    for (int v = rect.v0; v <= rect.v1; ++v) {
      const Vec3 base = ay * rayY_[static_cast<std::size_t>(v)] + az;
      const std::size_t row = static_cast<std::size_t>(v) * w;
      for (int u = rect.u0; u <= rect.u1; ++u) {
        const Vec3 d = base + ax * rayX_[static_cast<std::size_t>(u)];
        const float a = d.squaredNorm();
        const float b = o.dot(d);
        const float disc = b * b - a * cc;
        if (disc <= 0.0f) continue;
        const float t = (-b - std::sqrt(disc)) / a;
        const std::size_t idx = row + static_cast<std::size_t>(u);
        if (t > 0.0f && t < z[idx]) {
          z[idx] = t;
          if constexpr (!kProjector) part_[idx] = e.part;
        }
      }
    }
  }
}

void DepthRenderer::render(const BodySurface& body, const SceneBackground& bg,
                           std::uint64_t frameIndex) noexcept {
  const int w = in_.width, h = in_.height;
  const auto ws = static_cast<std::size_t>(w);

  // 1. Background planes (ray parameter = camera z because every ray has d.z = 1).
  for (int v = 0; v < h; ++v) {
    const float dy = rayY_[static_cast<std::size_t>(v)];
    const std::size_t row = static_cast<std::size_t>(v) * ws;
    for (int u = 0; u < w; ++u) {
      const float dx = rayX_[static_cast<std::size_t>(u)];
      float best = kInf;
      for (std::size_t k = 0; k < bg.count; ++k) {
        const Plane& p = bg.planes[k];
        const float nd = p.normal.x() * dx + p.normal.y() * dy + p.normal.z();
        const float t = p.offset / nd;
        if (nd != 0.0f && t > 0.0f && t < best) best = t;
      }
      z_[row + static_cast<std::size_t>(u)] = best;
    }
  }
  std::fill(part_.begin(), part_.end(), BodyPart::None);
  std::fill(zProj_.begin(), zProj_.end(), kInf);

  // 2. The body into the camera's and the projector's depth maps.
  rasterise<false>(body, z_, 0.0f);
  if (imp_.projectorShadow) rasterise<true>(body, zProj_, kProjectorBaseline);

  // 3. What the sensor measures.
  // The model's raw is linear in 1/mm: raw = rawA - rawB / mm (kinect::mmToDisparity).
  const double rawInf = rawFromMm(std::numeric_limits<double>::infinity(), imp_.disparity);
  const auto rawA = static_cast<float>(rawInf);
  const auto rawB = static_cast<float>(rawInf - rawFromMm(1.0, imp_.disparity));
  const float fb = in_.fx * kProjectorBaseline;
  const std::uint64_t frameSeed = mix64(seed_ ^ (frameIndex * 0x9E3779B97F4A7C15ull));
  const auto edgeLimit = static_cast<std::uint32_t>(imp_.edgeDropout * 65536.0f);
  const auto dropLimit = static_cast<std::uint32_t>(imp_.randomDropout * 65536.0f);
  for (int v = 0; v < h; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * ws;
    for (int u = 0; u < w; ++u) {
      const std::size_t idx = row + static_cast<std::size_t>(u);
      const float z = z_[idx];
      std::uint16_t raw = kRawNoReading;
      if (z >= imp_.minRange && z <= imp_.maxRange) {
        bool ok = true;
        if (imp_.projectorShadow) {
          const auto up = static_cast<int>(std::lround(static_cast<float>(u) - fb / z));
          ok = up >= 0 && up < w && zProj_[row + static_cast<std::size_t>(up)] >= z - 0.02f;
        }
        const std::uint64_t hsh = mix64(frameSeed + idx);
        const auto uni = static_cast<std::uint32_t>(hsh >> 48);
        if (ok) {
          const float jump = imp_.edgeJump;
          const bool edge = (u > 0 && std::fabs(z_[idx - 1] - z) > jump) ||
                            (u + 1 < w && std::fabs(z_[idx + 1] - z) > jump) ||
                            (v > 0 && std::fabs(z_[idx - ws] - z) > jump) ||
                            (v + 1 < h && std::fabs(z_[idx + ws] - z) > jump);
          if ((edge && uni < edgeLimit) || uni < dropLimit) ok = false;
        }
        if (ok) {
          // Irwin-Hall of three 16-bit uniforms: mean 1.5, variance 1/4.
          const float g = (static_cast<float>(hsh & 0xFFFF) + static_cast<float>((hsh >> 16) & 0xFFFF) +
                           static_cast<float>((hsh >> 32) & 0xFFFF)) * (1.0f / 65536.0f) - 1.5f;
          const float rf = rawA - rawB / (z * 1000.0f) + imp_.disparityNoise * 2.0f * g;
          const long r = std::lround(rf);
          if (r >= 0 && r < kRawNoReading && table_[static_cast<std::size_t>(r)] != 0)
            raw = static_cast<std::uint16_t>(r);
        }
      }
      raw_[idx] = raw;
      mm_[idx] = table_[raw];
    }
  }
}

bool DepthRenderer::surfacePoint(int u, int v, Vec3& out) const noexcept {
  if (u < 0 || v < 0 || u >= in_.width || v >= in_.height) return false;
  const float z = z_[static_cast<std::size_t>(v * in_.width + u)];
  if (!std::isfinite(z)) return false;
  out = Vec3(rayX_[static_cast<std::size_t>(u)] * z, rayY_[static_cast<std::size_t>(v)] * z, z);
  return true;
}

SceneBackground roomBackground(const RigidTransform& roomToCamera, float wallZ) {
  SceneBackground bg;
  auto add = [&](const Vec3& nRoom, float dRoom) {
    const Vec3 n = roomToCamera.rotation * nRoom;
    bg.planes[bg.count++] = {n, dRoom + n.dot(roomToCamera.translation)};
  };
  add(Vec3::UnitY(), 0.0f);  // floor
  add(Vec3::UnitZ(), wallZ); // back wall behind the person
  return bg;
}

}  // namespace tandem::virt
