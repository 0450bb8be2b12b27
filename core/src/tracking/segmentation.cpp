#include "core/tracking/segmentation.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace tandem::tracking {

namespace {

constexpr std::uint16_t kBackgroundStableFrames = 15;  // half a second at 30 Hz before trusted
constexpr std::size_t kFloorSamples = 1536;
constexpr int kRansacIterations = 100;
constexpr float kFloorInlierM = 0.03f;

}  // namespace

void Segmenter::configure(const Intrinsics& in, const SegmentationOptions& options) {
  in_ = in;
  options_ = options;
  stride_ = std::max(1, (in.width + options.maxGridWidth - 1) / options.maxGridWidth);
  gw_ = in.width / stride_;
  gh_ = in.height / stride_;
  const auto n = static_cast<std::size_t>(gw_) * static_cast<std::size_t>(gh_);
  points_.assign(n, Vec3::Zero());
  fg_.assign(n, 0);
  label_.assign(n, 0);
  stack_.assign(n, 0);
  background_.assign(n, 0.0f);
  nearCount_.assign(n, 0);
  components_.assign(n / 2 + 2, Component{});
  groupOf_.assign(n / 2 + 2, 0);
  personCells_.assign(n, 0);
  sample_.assign(kFloorSamples, 0);
  reset();
}

void Segmenter::reset() noexcept {
  std::fill(background_.begin(), background_.end(), 0.0f);
  std::fill(nearCount_.begin(), nearCount_.end(), std::uint16_t{0});
  personCount_ = 0;
  componentCount_ = 0;
  personLabel_ = -1;
  havePrevious_ = false;
  floorValid_ = false;
  floorScore_ = 0;
  rng_ = 0x9e3779b9u;
}

// The per-cell loops below read the members they need into locals first: the stores through the
// buffers could otherwise alias them, and every cell would reload them.
void Segmenter::backProject(const DepthFrameView& frame) noexcept {
  const float ifx = 1.0f / in_.fx, ify = 1.0f / in_.fy;
  const float cx = in_.cx, minZ = options_.minDepthM, maxZ = options_.maxDepthM;
  const int gw = gw_, stride = stride_;
  for (int gy = 0; gy < gh_; ++gy) {
    const int v = gy * stride;
    const float ry = (static_cast<float>(v) - in_.cy) * ify;
    const std::uint16_t* row = frame.millimetres.data() +
                               static_cast<std::size_t>(v) * static_cast<std::size_t>(in_.width);
    Vec3* out = points_.data() + static_cast<std::size_t>(gy) * static_cast<std::size_t>(gw);
    for (int gx = 0; gx < gw; ++gx) {
      const int u = gx * stride;
      const float z = static_cast<float>(row[u]) * 0.001f;
      if (z < minZ || z > maxZ) {
        out[gx] = Vec3::Zero();
        continue;
      }
      out[gx] = Vec3((static_cast<float>(u) - cx) * ifx * z, ry * z, z);
    }
  }
}

// RANSAC over a fixed sample of valid cells: planes whose normal lies near the prior up, scored by
// their inliers, refined by least squares (the smallest principal axis of the inliers).
void Segmenter::fitFloor(const std::optional<Vec3>& up) noexcept {
  const Vec3 prior = up ? *up : Vec3(0, -1, 0);
  const float cosMax =
      up ? std::cos(10.0f * 3.14159265f / 180.0f) : std::cos(35.0f * 3.14159265f / 180.0f);
  const std::size_t n = points_.size();
  std::size_t count = 0;
  // Deterministic spread sample: a fixed stride through the grid with a varying start.
  const std::size_t step = std::max<std::size_t>(1, n / kFloorSamples);
  for (std::size_t i = (rng_ % step); i < n && count < kFloorSamples; i += step) {
    if (points_[i].z() > 0) sample_[count++] = static_cast<std::int32_t>(i);
  }
  auto next = [this]() {
    rng_ ^= rng_ << 13;
    rng_ ^= rng_ >> 17;
    rng_ ^= rng_ << 5;
    return rng_;
  };
  if (count < 64) {
    floorValid_ = false;
    return;
  }
  Vec3 bestN = Vec3::Zero();
  float bestD = 0;
  std::size_t bestScore = 0;
  // The floor lies in the lower part of the image of an upright sensor: triples are drawn from the
  // lower half of the sample (it is in raster order); the last frame's floor is a candidate too.
  const std::size_t lower = count / 2;
  // The floor does not move: while last frame's plane still holds most of its inliers only a few
  // fresh hypotheses are tried.
  int iterations = kRansacIterations;
  if (floorValid_ && prior.dot(floorNormal_) >= cosMax) {
    std::size_t held = 0;
    for (std::size_t k = 0; k < count; ++k)
      held += std::fabs(floorNormal_.dot(points_[static_cast<std::size_t>(sample_[k])]) +
                        floorOffset_) < kFloorInlierM;
    if (held * 10 >= floorScore_ * 8) iterations = 8;
  }
  for (int it = -1; it < iterations; ++it) {
    Vec3 nn;
    float d;
    if (it < 0) {
      if (!floorValid_) continue;
      nn = floorNormal_;
      d = floorOffset_;
      if (nn.dot(prior) < cosMax) continue;
    } else {
      const Vec3& a = points_[static_cast<std::size_t>(sample_[lower + next() % (count - lower)])];
      const Vec3& b = points_[static_cast<std::size_t>(sample_[lower + next() % (count - lower)])];
      const Vec3& c = points_[static_cast<std::size_t>(sample_[lower + next() % (count - lower)])];
      nn = (b - a).cross(c - a);
      const float len = nn.norm();
      if (len < 1e-6f) continue;
      nn /= len;
      if (nn.dot(prior) < 0) nn = -nn;
      if (nn.dot(prior) < cosMax) continue;
      d = -nn.dot(a);
    }
    std::size_t score = 0;
    std::size_t below = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const float h = nn.dot(points_[static_cast<std::size_t>(sample_[k])]) + d;
      if (std::fabs(h) < kFloorInlierM)
        ++score;
      else if (h < -0.15f)
        ++below;
    }
    // The floor has (almost) nothing under it.
    if (below * 20 > count) continue;
    if (score > bestScore) {
      bestScore = score;
      bestN = nn;
      bestD = d;
    }
  }
  if (bestScore < std::max<std::size_t>(48, count / 25)) {
    floorValid_ = false;
    return;
  }
  Vec3 mean = Vec3::Zero();
  std::size_t m = 0;
  float minX = 1e9f, maxX = -1e9f;
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3& p = points_[static_cast<std::size_t>(sample_[k])];
    if (std::fabs(bestN.dot(p) + bestD) < kFloorInlierM) {
      mean += p;
      ++m;
      minX = std::min(minX, p.x());
      maxX = std::max(maxX, p.x());
    }
  }
  // A floor spans the view; a horizontal slice of a person (the soles) does not.
  if (maxX - minX < 1.0f) {
    floorValid_ = false;
    return;
  }
  mean /= static_cast<float>(m);
  Mat3 cov = Mat3::Zero();
  for (std::size_t k = 0; k < count; ++k) {
    const Vec3& p = points_[static_cast<std::size_t>(sample_[k])];
    if (std::fabs(bestN.dot(p) + bestD) < kFloorInlierM) cov += (p - mean) * (p - mean).transpose();
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
  Vec3 nn = eig.eigenvectors().col(0);
  if (nn.dot(prior) < 0) nn = -nn;
  if (nn.dot(prior) < cosMax) nn = bestN;
  floorNormal_ = nn;
  floorOffset_ = -nn.dot(mean);
  // The inliers' spread along the normal: the smallest eigenvalue of their scatter (when the
  // refined normal was not kept, their RMS height about it).
  float spread2 = eig.eigenvalues()(0) / static_cast<float>(m);
  if (nn == bestN) {
    double s2 = 0;
    for (std::size_t k = 0; k < count; ++k) {
      const float hk = nn.dot(points_[static_cast<std::size_t>(sample_[k])]) + floorOffset_;
      if (std::fabs(bestN.dot(points_[static_cast<std::size_t>(sample_[k])]) + bestD) <
          kFloorInlierM)
        s2 += static_cast<double>(hk * hk);
    }
    spread2 = static_cast<float>(s2 / static_cast<double>(m));
  }
  floorSpread_ = std::sqrt(std::max(0.0f, spread2));
  floorValid_ = true;
  floorScore_ = bestScore;
}

void Segmenter::label() noexcept {
  std::fill(label_.begin(), label_.end(), 0);
  componentCount_ = 0;
  const std::size_t cap = components_.size();
  const float cellX = static_cast<float>(stride_) / in_.fx,
              cellY = static_cast<float>(stride_) / in_.fy;
  std::int32_t next = 1;
  const auto w = static_cast<std::int32_t>(gw_), h = static_cast<std::int32_t>(gh_);
  const Vec3* points = points_.data();
  const std::uint8_t* fg = fg_.data();
  std::int32_t* label = label_.data();
  std::int32_t* stack = stack_.data();
  const Vec3 up = up_;
  // Neighbours join when their depths differ by less than this (the sensor's step grows with z^2).
  const auto jump = [jumpM = options_.jumpM, jumpPerM2 = options_.jumpPerM2](float z) {
    return jumpM + jumpPerM2 * z * z;
  };
  for (std::int32_t start = 0; start < w * h; ++start) {
    if (!fg[start] || label[start]) continue;
    const std::int32_t lab = next++;
    Component c;
    c.label = lab;
    c.boxMin = Vec3::Constant(1e9f);
    c.boxMax = Vec3::Constant(-1e9f);
    c.minUp = 1e9f;
    c.maxUp = -1e9f;
    // The stack holds cells as (y << 16) | x (a grid is far under 32768 cells a side; the tracker
    // takes at most 4096): no division per cell.
    std::size_t top = 0;
    stack[top++] = ((start / w) << 16) | (start % w);
    label[start] = lab;
    while (top) {
      const std::int32_t xy = stack[--top];
      const std::int32_t x = xy & 0xffff, y = xy >> 16;
      const std::int32_t i = y * w + x;
      const Vec3& p = points[i];
      ++c.cells;
      c.areaM2 += p.z() * p.z() * cellX * cellY;
      c.centroid += p;
      c.boxMin = c.boxMin.cwiseMin(p);
      c.boxMax = c.boxMax.cwiseMax(p);
      const float hu = up.dot(p);
      c.minUp = std::min(c.minUp, hu);
      c.maxUp = std::max(c.maxUp, hu);
      const float j = jump(p.z());
      const std::int32_t nb[4] = {x > 0 ? i - 1 : -1, x + 1 < w ? i + 1 : -1, y > 0 ? i - w : -1,
                                  y + 1 < h ? i + w : -1};
      const std::int32_t nxy[4] = {xy - 1, xy + 1, xy - (1 << 16), xy + (1 << 16)};
      for (int n = 0; n < 4; ++n) {
        const std::int32_t k = nb[n];
        if (k < 0) continue;
        if (!fg[k] || label[k]) continue;
        if (std::fabs(points[k].z() - p.z()) > j) continue;
        label[k] = lab;
        stack[top++] = nxy[n];
      }
    }
    c.centroid /= static_cast<float>(c.cells);
    if (componentCount_ < cap) components_[componentCount_++] = c;
  }
}

// Regions of one body cut apart by missing readings (the sensor has no depth for a few pixels
// along depth edges: between an arm and the torso's side, around a forearm held across the waist)
// or by a depth step (a forearm in front of the hip, whose edge the sensor keeps) are joined when
// they face each other directly or across a run of cells without depth no wider than bridgePx,
// their depths differ by at most half again the step that joins neighbours (label(); measured on
// the six exercises, 1.5 and 2 times join the same bodies, 3 times joins the person to the room),
// and the two together stay a person's size. Regions are merged into the lower label, whose
// component then holds the sums; this runs before the person is chosen, so a body cut in two halves
// is chosen whole.
void Segmenter::joinTouching() noexcept {
  const std::size_t stored = componentCount_;
  if (stored < 2) return;
  for (std::size_t k = 0; k < stored; ++k) groupOf_[k] = static_cast<std::int32_t>(k);
  const auto root = [this](std::int32_t k) {
    while (groupOf_[static_cast<std::size_t>(k)] != k) {
      groupOf_[static_cast<std::size_t>(k)] =
          groupOf_[static_cast<std::size_t>(groupOf_[static_cast<std::size_t>(k)])];
      k = groupOf_[static_cast<std::size_t>(k)];
    }
    return k;
  };
  const int gap = std::max(1, (options_.bridgePx + stride_ - 1) / stride_);
  const auto w = static_cast<std::int32_t>(gw_), h = static_cast<std::int32_t>(gh_);
  const std::int32_t* label = label_.data();
  const Vec3* points = points_.data();
  const float jumpM = options_.jumpM, jumpPerM2 = options_.jumpPerM2;
  const float maxHeight = options_.maxPersonHeightM, maxWidth = options_.maxPersonWidthM;
  std::size_t merges = 0;
  const auto join = [&](std::int32_t a, std::int32_t b) {
    const std::int32_t ra = root(a - 1), rb = root(b - 1);
    if (ra == rb) return;
    const Component& ca = components_[static_cast<std::size_t>(ra)];
    const Component& cb = components_[static_cast<std::size_t>(rb)];
    const Vec3 lo = ca.boxMin.cwiseMin(cb.boxMin), hi = ca.boxMax.cwiseMax(cb.boxMax);
    const float minUp = std::min(ca.minUp, cb.minUp), maxUp = std::max(ca.maxUp, cb.maxUp);
    if (maxUp - minUp > maxHeight || hi.x() - lo.x() > maxWidth) return;
    const std::int32_t keep = std::min(ra, rb), gone = std::max(ra, rb);
    Component& into = components_[static_cast<std::size_t>(keep)];
    const Component& from = components_[static_cast<std::size_t>(gone)];
    const float n = static_cast<float>(into.cells + from.cells);
    into.centroid = (into.centroid * static_cast<float>(into.cells) +
                     from.centroid * static_cast<float>(from.cells)) /
                    n;
    into.cells += from.cells;
    into.areaM2 += from.areaM2;
    into.boxMin = lo;
    into.boxMax = hi;
    into.minUp = minUp;
    into.maxUp = maxUp;
    groupOf_[static_cast<std::size_t>(gone)] = keep;
    ++merges;
  };
  for (std::int32_t y = 0; y < h; ++y) {
    for (std::int32_t x = 0; x < w; ++x) {
      const std::int32_t i = y * w + x;
      const std::int32_t a = label[i];
      if (a <= 0 || static_cast<std::size_t>(a - 1) >= stored) continue;
      const float z = points[i].z();
      const float jump = jumpM + jumpPerM2 * z * z;
      // Rightwards and downwards only: a pair facing each other is seen once, from its first cell.
      for (const bool down : {false, true}) {
        for (std::int32_t k = 1; k <= gap + 1; ++k) {
          const std::int32_t nx = down ? x : x + k, ny = down ? y + k : y;
          if (nx >= w || ny >= h) break;
          const std::int32_t j = ny * w + nx;
          if (points[j].z() <= 0) continue;  // still in the gap
          const std::int32_t b = label[j];
          if (b > 0 && b != a && static_cast<std::size_t>(b - 1) < stored &&
              std::fabs(points[j].z() - z) <= 1.5f * jump)
            join(a, b);
          break;
        }
      }
    }
  }
  if (merges == 0) return;
  // Every cell takes its group's label; a merged-away component is left empty.
  for (std::size_t k = 0; k < stored; ++k) {
    if (root(static_cast<std::int32_t>(k)) != static_cast<std::int32_t>(k)) {
      components_[k].cells = 0;
      components_[k].areaM2 = 0;
    }
  }
  std::int32_t* labels = label_.data();
  for (std::size_t i = 0, n = label_.size(); i < n; ++i) {
    const std::int32_t l = labels[i];
    if (l <= 0 || static_cast<std::size_t>(l - 1) >= stored) continue;
    labels[i] = root(l - 1) + 1;
  }
}

void Segmenter::choosePerson() noexcept {
  personLabel_ = -1;
  float best = 0;
  std::size_t bestIndex = 0;
  for (std::size_t k = 0; k < componentCount_; ++k) {
    const Component& c = components_[k];
    if (c.areaM2 < options_.minPersonAreaM2 || c.areaM2 > options_.maxPersonAreaM2) continue;
    const float height = c.maxUp - c.minUp;
    // Width across the view: the extent in the camera's x (the person stands roughly upright).
    const float width = c.boxMax.x() - c.boxMin.x();
    if (height < options_.minPersonHeightM || height > options_.maxPersonHeightM) continue;
    if (width > options_.maxPersonWidthM) continue;
    float score = c.areaM2;
    if (havePrevious_ && (c.centroid - previousCentroid_).norm() < 0.6f) score *= 3.0f;
    if (score > best) {
      best = score;
      bestIndex = k;
      personLabel_ = c.label;
    }
  }
  personCount_ = 0;
  if (personLabel_ < 0) {
    havePrevious_ = false;
    return;
  }
  person_ = components_[bestIndex];
  // Small regions within the person's bounds (a limb cut off by a depth jump) join the person.
  const Vec3 lo = person_.boxMin - Vec3::Constant(0.12f),
             hi = person_.boxMax + Vec3::Constant(0.12f);
  for (std::size_t k = 0; k < componentCount_; ++k) {
    Component& c = components_[k];
    if (c.label == personLabel_ || c.areaM2 > 0.5f * person_.areaM2) continue;
    if ((c.centroid.array() < lo.array()).any() || (c.centroid.array() > hi.array()).any())
      continue;
    c.label = -c.label;  // marked: joins
  }
  std::int32_t* label = label_.data();
  std::int32_t* cells = personCells_.data();
  const Component* components = components_.data();
  const std::int32_t person = personLabel_;
  const std::size_t stored = componentCount_;
  std::size_t count = 0;
  for (std::size_t i = 0, n = label_.size(); i < n; ++i) {
    const std::int32_t l = label[i];
    if (l == 0) continue;
    bool joins = l == person;
    if (!joins) {
      // Region labels are assigned in order, so components_[l - 1] is region l when stored.
      const auto idx = static_cast<std::size_t>(l - 1);
      joins = idx < stored && components[idx].label == -l;
    }
    if (joins) {
      label[i] = person;
      cells[count++] = static_cast<std::int32_t>(i);
    }
  }
  personCount_ = count;
  havePrevious_ = true;
  previousCentroid_ = person_.centroid;
  if (floorValid_) growFeet();
}

float Segmenter::footHeight() const {
  return std::clamp(options_.floorSpreads * floorSpread_, options_.minFootHeightM,
                    options_.floorMarginM);
}

void Segmenter::growFeet() noexcept {
  // From the person's cells in the floor's band, into the band's other cells that stand above the
  // floor's noise and whose depth continues the person's (the same jump as the regions): a foot
  // joins, the floor under and around it (below footHeight()) does not. The background model is
  // not asked: the floor behind a foot lies within its tolerance.
  const float low = footHeight(), band = options_.footBandM;
  const auto w = static_cast<std::int32_t>(gw_), h = static_cast<std::int32_t>(gh_);
  const Vec3* points = points_.data();
  std::int32_t* label = label_.data();
  std::int32_t* stack = stack_.data();
  std::int32_t* cells = personCells_.data();
  const std::int32_t person = personLabel_;
  const Vec3 normal = floorNormal_;
  const float offset = floorOffset_, jumpM = options_.jumpM, jumpPerM2 = options_.jumpPerM2;
  auto inBand = [&](std::int32_t i) {
    const float z = points[i].z();
    if (z <= 0) return false;
    const float above = normal.dot(points[i]) + offset;
    return above > low && above <= band;
  };
  std::size_t top = 0;
  const std::size_t own = personCount_;
  for (std::size_t k = 0; k < own; ++k)
    if (normal.dot(points[cells[k]]) + offset <= band) stack[top++] = cells[k];
  std::size_t count = personCount_;
  while (top) {
    const std::int32_t i = stack[--top];
    const std::int32_t x = i % w, y = i / w;
    const float z = points[i].z(), j = jumpM + jumpPerM2 * z * z;
    const std::int32_t nb[4] = {x > 0 ? i - 1 : -1, x + 1 < w ? i + 1 : -1, y > 0 ? i - w : -1,
                                y + 1 < h ? i + w : -1};
    for (const std::int32_t k : nb) {
      if (k < 0 || label[k] == person || !inBand(k)) continue;
      if (std::fabs(points[k].z() - z) > j) continue;
      label[k] = person;
      cells[count++] = k;
      stack[top++] = k;
    }
  }
  personCount_ = count;
}

void Segmenter::updateBackground() noexcept {
  const Vec3* points = points_.data();
  const std::int32_t* label = label_.data();
  float* background = background_.data();
  std::uint16_t* nearCount = nearCount_.data();
  const std::int32_t person = personLabel_;
  const float tolM = options_.backgroundTolM, rate = options_.backgroundRate;
  const auto adopt =
      static_cast<std::uint16_t>(kBackgroundStableFrames + options_.backgroundAdoptFrames);
  for (std::size_t i = 0, n = points_.size(); i < n; ++i) {
    const float z = points[i].z();
    if (z <= 0 || label[i] == person) continue;
    float& bg = background[i];
    const float tol = tolM + 0.01f * z * z;
    if (bg <= 0 || z > bg + tol) {
      bg = z;  // farther than the model: what stood in front has gone
      nearCount[i] = 1;
    } else if (z >= bg - tol) {
      bg += rate * (z - bg);
      if (nearCount[i] < kBackgroundStableFrames) ++nearCount[i];
    } else if (++nearCount[i] > adopt) {
      bg = z;  // a new object stood still long enough: it is background now
      nearCount[i] = kBackgroundStableFrames;
    }
  }
}

bool Segmenter::segment(const DepthFrameView& frame, const std::optional<Vec3>& up) noexcept {
  if (frame.intrinsics.width != in_.width || frame.intrinsics.height != in_.height ||
      frame.millimetres.size() <
          static_cast<std::size_t>(in_.width) * static_cast<std::size_t>(in_.height)) {
    personCount_ = 0;
    return false;
  }
  backProject(frame);
  fitFloor(up);
  up_ = up ? *up : (floorValid_ ? floorNormal_ : Vec3(0, -1, 0));
  const Vec3* points = points_.data();
  const float* background = background_.data();
  const std::uint16_t* nearCount = nearCount_.data();
  std::uint8_t* fg = fg_.data();
  const bool floorValid = floorValid_;
  const Vec3 floorNormal = floorNormal_;
  const float floorOffset = floorOffset_, floorMargin = options_.floorMarginM,
              tolM = options_.backgroundTolM;
  for (std::size_t i = 0, n = points_.size(); i < n; ++i) {
    const Vec3& p = points[i];
    const float z = p.z();
    bool f = z > 0;
    if (f && floorValid) {
      const float h = floorNormal.dot(p) + floorOffset;
      f = h > floorMargin;
    }
    if (f && background[i] > 0 && nearCount[i] >= kBackgroundStableFrames) {
      const float tol = tolM + 0.01f * z * z;
      f = z < background[i] - tol;
    }
    fg[i] = f ? 1 : 0;
  }
  label();
  joinTouching();
  choosePerson();
  updateBackground();
  return personCount_ > 0;
}

}  // namespace tandem::tracking
