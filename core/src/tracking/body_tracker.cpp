#include "core/tracking/body_tracker.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace tandem::tracking {

namespace {

using J = Joint;
constexpr std::size_t idx(J j) {
  return static_cast<std::size_t>(j);
}

// The mean of the visible half of a cylinder's surface, sampled evenly across the image, lies
// (pi / 4) r in front of its axis: the axis is that far behind the points along the view ray.
constexpr float kFrontHalfMean = 0.785398f;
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
// the upper arm lies less than the depth margin in front of it, and that test must stay (measured:
// with the arms' parts too, hidden elbows reported Tracked rose from 3 to 16 %).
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
bool directionFrom(const Vec3& o, const Mat3& scatter, const Vec3& sum, Vec3& dir) {
  Eigen::SelfAdjointEigenSolver<Mat3> eig(scatter);
  Vec3 d = eig.eigenvectors().col(2);
  if (!d.allFinite()) return false;
  if (d.dot(sum) < 0) d = -d;
  (void)o;
  dir = d.normalized();
  return true;
}

Vec3 orthogonalised(const Vec3& v, const Vec3& axis) {
  Vec3 w = v - axis * axis.dot(v);
  const float n = w.norm();
  return n > 1e-6f ? Vec3(w / n) : Vec3(axis.unitOrthogonal());
}

}  // namespace

BodyTracker::BodyTracker(const TrackerConfig& config) : config_(config) {}

Result<BodyTracker> BodyTracker::create(const TrackerConfig& config) {
  const Intrinsics& in = config.intrinsics;
  if (in.width < 32 || in.height < 24 || in.width > 4096 || in.height > 4096)
    return fail(ErrorCode::InvalidArgument,
                "tracking: image size must be within 32x24 .. 4096x4096");
  if (!(in.fx > 1 && in.fy > 1) || !std::isfinite(in.cx) || !std::isfinite(in.cy))
    return fail(ErrorCode::InvalidArgument, "tracking: focal lengths must be positive");
  if (config.maxPoints < 200 || config.maxPoints > 100000)
    return fail(ErrorCode::InvalidArgument, "tracking: maxPoints must be within 200..100000");
  if (config.fitIterations < 1 || config.fitIterations > 20)
    return fail(ErrorCode::InvalidArgument, "tracking: fitIterations must be within 1..20");
  if (!(config.partialArea >= 0 && config.partialArea < 1) || config.partialHoldFrames < 0)
    return fail(ErrorCode::InvalidArgument,
                "tracking: partialArea must be within 0..1 and partialHoldFrames >= 0");
  BodyTracker t(config);
  t.seg_.configure(in, config.segmentation);
  t.view_.configure(in, t.seg_.stride(), t.seg_.gridWidth(), t.seg_.gridHeight());
  t.points_.assign(config.maxPoints, Vec3::Zero());
  t.part_.assign(config.maxPoints, -1);
  t.dist_.assign(config.maxPoints, 0.0f);
  t.near_.assign(config.maxPoints, 0);
  t.nearOther_.assign(config.maxPoints, 0.0f);
  t.coords_.assign(3 * config.maxPoints, 0.0f);
  t.partDist_.assign(config.maxPoints, 0.0f);
  const auto cells =
      static_cast<std::size_t>(t.seg_.gridWidth()) * static_cast<std::size_t>(t.seg_.gridHeight());
  t.geo_.assign(cells, 0.0f);
  t.heap_.assign(cells, HeapEntry{});
  t.heapPos_.assign(cells, -1);
  t.edge_.assign(4 * cells, 0.0f);
  t.hop_.assign(4 * cells, 1);
  t.piece_.assign(cells, -1);
  t.pieceSize_.assign(cells, 0);
  t.stack_.assign(cells, 0);
  t.reset();
  return t;
}

void BodyTracker::reset() noexcept {
  seg_.reset();
  tracking_ = false;
  haveModel_ = false;
  framesSinceInit_ = 0;
  widthSum_ = 0;
  widthFrames_ = 0;
  armSampleCount_ = 0;
  armScale_ = 1.0f;
  recoverTick_ = 0;
  partShown_.fill(1.0f);
  areaMean_ = 0;
  heldFrames_ = 0;
  model_ = bodyModelForStature(1.70f);
  diag_ = {};
  out_ = Skeleton{};
}

namespace {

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
  float bx, by, bz, ux, uy, uz, lx, ly, lz, fx, fy, fz, len, hw, hd;
};
// A capsule: the segment a + t ab (t in [0, 1]) and its radius.
struct CapsuleShape {
  float ax, ay, az, abx, aby, abz, len2, r;
};
struct SphereShape {
  float cx, cy, cz, r;
};

TorsoShape torsoShape(const Vec3& hipCentre, const Vec3& up, const Vec3& left, const Vec3& fwd,
                      const BodyModel& m) {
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
          m.torsoHalfDepth};
}

CapsuleShape capsuleShape(const Vec3& a, const Vec3& b, float r) {
  const Vec3 ab = b - a;
  return {a.x(), a.y(), a.z(), ab.x(), ab.y(), ab.z(), ab.squaredNorm(), r};
}

// Distance to the elliptic cylinder's surface: radially, the point's distance from the axis less
// the ellipse's radius in its direction; beyond the ends, the distance past them.
inline float torsoDistance(const TorsoShape& s, float x, float y, float z) {
  const float qx = x - s.bx, qy = y - s.by, qz = z - s.bz;
  const float along = dot3(qx, qy, qz, s.ux, s.uy, s.uz);
  const float over = std::max(std::max(0.0f, -along), along - s.len);
  const float l = dot3(qx, qy, qz, s.lx, s.ly, s.lz), f = dot3(qx, qy, qz, s.fx, s.fy, s.fz);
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

}  // namespace

void BodyTracker::gatherPoints() noexcept {
  const auto cells = seg_.personCells();
  const std::size_t k = (cells.size() + config_.maxPoints - 1) / config_.maxPoints;
  const std::size_t step = std::max<std::size_t>(1, k);
  count_ = 0;
  float* x = coords_.data();
  float* y = x + config_.maxPoints;
  float* z = y + config_.maxPoints;
  for (std::size_t i = 0; i < cells.size() && count_ < config_.maxPoints; i += step) {
    const Vec3& p = seg_.point(cells[i]);
    x[count_] = p.x();
    y[count_] = p.y();
    z[count_] = p.z();
    points_[count_++] = p;
  }
  pointStride_ = static_cast<float>(seg_.stride()) * std::sqrt(static_cast<float>(step));
}

float BodyTracker::partDistance(std::size_t part, const Vec3& p) const noexcept {
  if (part == static_cast<std::size_t>(Part::Torso))
    return torsoDistance(torsoShape(joint_[idx(J::HipCenter)], up_, left_, fwd_, model_), p.x(),
                         p.y(), p.z());
  if (part == static_cast<std::size_t>(Part::Head)) {
    const Vec3& h = joint_[idx(J::Head)];
    return sphereDistance({h.x(), h.y(), h.z(), model_.head}, p.x(), p.y(), p.z());
  }
  const PartAxis s = kPartAxis[part];
  return capsuleDistance(
      capsuleShape(joint_[idx(s.a)], joint_[idx(s.b)], model_.partRadius(static_cast<Part>(part))),
      p.x(), p.y(), p.z());
}

void BodyTracker::assign() noexcept {
  // Part by part over all points (vector loops), then the nearest part per point; the same result
  // as taking each point's parts in turn.
  partPoints_.fill(0);
  const std::size_t n = count_;
  const float* x = coords_.data();
  const float* y = x + config_.maxPoints;
  const float* z = y + config_.maxPoints;
  float* d = partDist_.data();
  float* best = dist_.data();
  std::int8_t* part = part_.data();
  std::fill_n(best, n, config_.outlierM);
  std::fill_n(part, n, std::int8_t{-1});
  const TorsoShape torso = torsoShape(joint_[idx(J::HipCenter)], up_, left_, fwd_, model_);
  keepNearest([&](float px, float py, float pz) { return torsoDistance(torso, px, py, pz); }, x, y,
              z, d, best, part, n, static_cast<std::int8_t>(Part::Torso));
  const Vec3& h = joint_[idx(J::Head)];
  const SphereShape head{h.x(), h.y(), h.z(), model_.head};
  keepNearest([&](float px, float py, float pz) { return sphereDistance(head, px, py, pz); }, x, y,
              z, d, best, part, n, static_cast<std::int8_t>(Part::Head));
  for (std::size_t k = static_cast<std::size_t>(Part::Head) + 1; k < kPartCount; ++k) {
    const PartAxis s = kPartAxis[k];
    const CapsuleShape c =
        capsuleShape(joint_[idx(s.a)], joint_[idx(s.b)], model_.partRadius(static_cast<Part>(k)));
    keepNearest([&](float px, float py, float pz) { return capsuleDistance(c, px, py, pz); }, x, y,
                z, d, best, part, n, static_cast<std::int8_t>(k));
  }
  std::size_t unexplained = 0;
  double residual = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int8_t bestPart = part_[i];
    if (bestPart < 0) {
      ++unexplained;
    } else {
      ++partPoints_[static_cast<std::size_t>(bestPart)];
      residual += dist_[i];
    }
  }
  const std::size_t explained = count_ - unexplained;
  diag_.fitResidualM =
      explained ? static_cast<float>(residual / static_cast<double>(explained)) : 0.0f;
  diag_.unexplainedFraction =
      count_ ? static_cast<float>(unexplained) / static_cast<float>(count_) : 1.0f;
}

void BodyTracker::placeTorsoJoints() noexcept {
  const Vec3 hc = joint_[idx(J::HipCenter)];
  joint_[idx(J::Spine)] = hc + up_ * model_.spineLower;
  const Vec3 sc = joint_[idx(J::Spine)] + up_ * model_.spineUpper;
  joint_[idx(J::ShoulderCenter)] = sc;
  joint_[idx(J::ShoulderLeft)] = sc + left_ * model_.shoulderHalf - up_ * model_.shoulderDrop;
  joint_[idx(J::ShoulderRight)] = sc - left_ * model_.shoulderHalf - up_ * model_.shoulderDrop;
  joint_[idx(J::HipLeft)] = hc + left_ * model_.hipHalf - up_ * model_.hipDrop;
  joint_[idx(J::HipRight)] = hc - left_ * model_.hipHalf - up_ * model_.hipDrop;
}

bool BodyTracker::fitTorso() noexcept {
  // One step of robust point-to-model ICP of the rigid torso (an elliptic cylinder from the hips
  // to the shoulders): each torso point is paired with the model's surface point under it, pairs
  // weighted by a Cauchy kernel on their distance (points of a limb in front of the torso count
  // little), and the rigid motion that best maps the model points onto the data (Kabsch, weighted)
  // moves the torso.
  const Vec3 base = joint_[idx(J::HipCenter)] - up_ * model_.hipDrop;
  const float len = model_.partLength(Part::Torso);
  const float w2 = model_.torsoHalfWidth, d2 = model_.torsoHalfDepth;
  Vec3 pc = Vec3::Zero(), cc = Vec3::Zero();
  double wsum = 0;
  std::size_t n = 0;
  auto modelPoint = [&](const Vec3& p) {
    const Vec3 q = p - base;
    const float a = std::clamp(q.dot(up_), 0.0f, len);
    const float l = q.dot(left_), f = q.dot(fwd_);
    const float rho = std::sqrt((l / w2) * (l / w2) + (f / d2) * (f / d2));
    const float k = rho > 1e-6f ? 1.0f / rho : 0.0f;
    return Vec3(base + up_ * a + left_ * (l * k) + fwd_ * (f * k));
  };
  auto weight = [](float d) { return 1.0f / (1.0f + (d / 0.03f) * (d / 0.03f)); };
  for (std::size_t i = 0; i < count_; ++i) {
    if (part_[i] != static_cast<std::int8_t>(Part::Torso)) continue;
    const float w = weight(dist_[i]);
    pc += w * points_[i];
    cc += w * modelPoint(points_[i]);
    wsum += w;
    ++n;
  }
  if (n < kMinTorsoPoints || wsum <= 0) return false;
  pc /= static_cast<float>(wsum);
  cc /= static_cast<float>(wsum);
  Mat3 h = Mat3::Zero();
  for (std::size_t i = 0; i < count_; ++i) {
    if (part_[i] != static_cast<std::int8_t>(Part::Torso)) continue;
    const float w = weight(dist_[i]);
    h += w * (modelPoint(points_[i]) - cc) * (points_[i] - pc).transpose();
  }
  Eigen::JacobiSVD<Mat3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 rot = svd.matrixV() * svd.matrixU().transpose();
  if (rot.determinant() < 0) {
    Mat3 v = svd.matrixV();
    v.col(2) *= -1.0f;
    rot = v * svd.matrixU().transpose();
  }
  if (!rot.allFinite()) rot = Mat3::Identity();
  const Vec3 t = pc - rot * cc;
  Vec3 hc = rot * joint_[idx(J::HipCenter)] + t;
  Vec3 up = (rot * up_).normalized();
  Vec3 left = orthogonalised(rot * left_, up);
  // A person stands upright within 60 degrees; facing the sensor within 90 degrees, forward
  // (left x up) points at the camera.
  if (up.dot(seg_.up()) < 0.5f) up = up_;
  left = orthogonalised(left, up);
  if (left.cross(up).dot(-hc) < 0 && std::fabs(left.cross(up).dot(hc.normalized())) > 0.5f)
    left = -left;
  // The torso's turn (yaw) is weakly seen from the front of the torso alone: a turned ellipse's
  // visible arc is fitted almost as well by a less turned one shifted sideways. The two thighs,
  // when both hang down, give the pelvis's left-right line directly: their axes' centres.
  Vec3 thighL = Vec3::Zero(), thighR = Vec3::Zero();
  float wl = 0, wr = 0;
  const auto tl = static_cast<std::int8_t>(Part::ThighL),
             tr = static_cast<std::int8_t>(Part::ThighR);
  const float shiftT = kFrontHalfMean * model_.thighRadius;
  for (std::size_t i = 0; i < count_; ++i) {
    if (part_[i] != tl && part_[i] != tr) continue;
    const float w = weight(dist_[i]);
    const Vec3 q = points_[i] + points_[i].normalized() * shiftT;
    if (part_[i] == tl) {
      thighL += w * q;
      wl += w;
    } else {
      thighR += w * q;
      wr += w;
    }
  }
  const Vec3 dirL = (joint_[idx(J::KneeLeft)] - joint_[idx(J::HipLeft)]).normalized();
  const Vec3 dirR = (joint_[idx(J::KneeRight)] - joint_[idx(J::HipRight)]).normalized();
  // Only when both thighs are well seen (a thigh half hidden behind the other biases its centre).
  const bool bothSeen = diag_.support[static_cast<std::size_t>(Part::ThighL)] > 0.5f &&
                        diag_.support[static_cast<std::size_t>(Part::ThighR)] > 0.5f;
  if (bothSeen && wl > 8 && wr > 8 && dirL.dot(-up) > 0.85f && dirR.dot(-up) > 0.85f) {
    Vec3 lr = orthogonalised(thighL / wl - thighR / wr, up);
    if (lr.dot(left) > 0.7f) left = orthogonalised(0.5f * left + 0.5f * lr, up);
  }
  up_ = up;
  left_ = left;
  fwd_ = left_.cross(up_);
  const Vec3 mean = hc;
  // Height along the spine from the top of the head: the highest person points within 8 cm of
  // the spine's line (across the view). The torso points' centre alone drifts (a torso placed low
  // takes in thigh points and sinks further); the crown does not.
  const Vec3 side = up_.cross(mean).normalized();
  const float axis = side.dot(mean);
  float top = -1e9f;
  std::size_t near = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (std::fabs(side.dot(points_[i]) - axis) > 0.08f) continue;
    top = std::max(top, up_.dot(points_[i]));
  }
  for (std::size_t i = 0; i < count_; ++i)
    if (std::fabs(side.dot(points_[i]) - axis) <= 0.08f && up_.dot(points_[i]) > top - 0.05f)
      ++near;
  const float expectTop = up_.dot(hc) + (model_.stature - model_.hipCentreHeight);
  if (near >= 3 && std::fabs(top - expectTop) < 0.25f) hc += up_ * (top - expectTop);
  joint_[idx(J::HipCenter)] = hc;
  placeTorsoJoints();
  return true;
}

void BodyTracker::fitHead() noexcept {
  const float shift = kFrontHalfMean * model_.head;
  Vec3 mean = Vec3::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (part_[i] != static_cast<std::int8_t>(Part::Head)) continue;
    mean += points_[i] + points_[i].normalized() * shift;
    ++n;
  }
  const Vec3 sc = joint_[idx(J::ShoulderCenter)];
  Vec3 dir = up_;
  if (n >= 8) {
    const Vec3 d = (mean / static_cast<float>(n) - sc).normalized();
    if (d.dot(up_) > 0.7f) dir = d;
  }
  joint_[idx(J::Head)] = sc + dir * model_.neck;
}

// The scatter and sum of a part's points seen from `from`, each point moved `shift` along its view
// ray (onto the part's axis, behind the visible surface) and weighted by a Cauchy kernel of its
// distance to the model; returns how many points the part has.
std::size_t BodyTracker::weightedScatter(Part part, const Vec3& from, float shift, Mat3& scatter,
                                         Vec3& sum) const noexcept {
  scatter = Mat3::Zero();
  sum = Vec3::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (part_[i] != static_cast<std::int8_t>(part)) continue;
    const Vec3 q = points_[i] + points_[i].normalized() * shift - from;
    const float w = 1.0f / (1.0f + (dist_[i] / 0.03f) * (dist_[i] / 0.03f));  // Cauchy kernel
    scatter += w * q * q.transpose();
    sum += w * q;
    ++n;
  }
  return n;
}

void BodyTracker::fitChain(Part upper, Part lower, std::size_t root, std::size_t mid,
                           std::size_t end, std::size_t tip, bool arm) noexcept {
  const Mat3 r = (Mat3() << left_, up_, fwd_).finished();
  // parent: the direction of the segment before this one (zero for the first), whose fold
  // against this one is limited: a knee or an elbow bends at most ~150 degrees (Kapandji, "The
  // Physiology of the Joints": knee flexion 140-160, elbow 145-160); a fit beyond it has taken the
  // parent's points and flipped. A direction beyond the limit is not taken: the last one holds,
  // brought within it.
  auto fitSegment = [&](Part part, const Vec3& from, std::size_t child, float length,
                        const Vec3& parent, float minCos) {
    const float shift = kFrontHalfMean * model_.partRadius(part);
    Mat3 scatter;
    Vec3 sum;
    const std::size_t n = weightedScatter(part, from, shift, scatter, sum);
    Vec3 dir = r * localDir_[child];
    const bool limited = parent.squaredNorm() > 0.5f;
    auto folds = [&](const Vec3& d) { return limited && d.dot(parent) < minCos; };
    if (n >= 6) {
      Vec3 d;
      if (directionFrom(from, scatter, sum, d)) {
        if (!folds(d)) dir = d;  // else the last direction holds
      }
    }
    if (folds(dir)) dir = (dir - parent * (dir.dot(parent) - minCos)).normalized();
    localDir_[child] = r.transpose() * dir;
    return Vec3(from + dir * length);
  };
  // The thigh's limit is the fold against the torso's down direction, taken as its parent.
  const Vec3 m =
      fitSegment(upper, joint_[root], mid, model_.partLength(upper),
                 arm ? Vec3(Vec3::Zero()) : Vec3(-up_), arm ? kMaxFoldCos : kMinThighDown);
  joint_[mid] = m;
  const float l2 = arm ? model_.forearm : model_.shin;
  const Vec3 e = fitSegment(lower, m, end, l2, (m - joint_[root]).normalized(), kMaxFoldCos);
  joint_[end] = e;
  const Vec3 d2 = (e - m) / l2;
  if (arm) {
    joint_[tip] = e + d2 * model_.hand;
  } else {
    // The foot points forwards and a little down from the ankle (15 degrees).
    const Vec3 f = (fwd_ * 0.966f - up_ * 0.259f).normalized();
    joint_[tip] = e + f * model_.foot;
  }
}

void BodyTracker::fitFoot(Part part, std::size_t knee, std::size_t ankle,
                          std::size_t tip) noexcept {
  // The foot from the ankle: the principal direction of its points seen from the ankle joint (the
  // feet's cells near the floor are kept by the segmentation, segmentation.hpp), held within the
  // ankle's range of motion against the shin (Kapandji, "The Physiology of the Joints": flexion
  // 20-30 degrees, extension 30-50 degrees from the foot square to the shin); with too few points
  // the last direction (in the torso's frame) holds.
  const Mat3 r = (Mat3() << left_, up_, fwd_).finished();
  const Vec3 a = joint_[ankle];
  const Vec3 shin = (a - joint_[knee]).normalized();
  // Standing, the forefoot joint lies 15 degrees under the ankle's horizontal (ankle 0.039 H,
  // forefoot joint about half of it, 0.09 H ahead): 75 degrees from the shin's downward line.
  const Vec3 neutral = (orthogonalised(fwd_, shin) * 0.966f + shin * 0.259f).normalized();
  constexpr float kMostFlexed = -0.259f;   // cos 105 degrees: 30 degrees of flexion
  constexpr float kMostExtended = 0.906f;  // cos 25 degrees: 50 degrees of extension
  auto within = [&](const Vec3& d) {
    const float c = d.dot(shin);
    return c >= kMostFlexed && c <= kMostExtended;
  };
  Vec3 dir = r * localDir_[tip];
  if (!(dir.squaredNorm() > 0.5f) || !within(dir)) dir = neutral;
  const float shift = kFrontHalfMean * model_.footRadius;
  Mat3 scatter;
  Vec3 sum;
  const std::size_t n = weightedScatter(part, a, shift, scatter, sum);
  Vec3 d;
  if (n >= 6 && directionFrom(a, scatter, sum, d) && within(d)) dir = d;
  localDir_[tip] = r.transpose() * dir;
  joint_[tip] = a + dir * model_.foot;
}

void BodyTracker::decideStates() noexcept {
  // Support of a part: its points against the points its visible area would give at its depth.
  std::array<bool, kPartCount> ok{};
  for (std::size_t k = 0; k < kPartCount; ++k) {
    const auto part = static_cast<Part>(k);
    const PartAxis s = kPartAxis[k];
    const Vec3 c = 0.5f * (joint_[idx(s.a)] + joint_[idx(s.b)]);
    const float z = std::max(0.3f, c.z());
    const float footprint =
        (z * pointStride_ / config_.intrinsics.fx) * (z * pointStride_ / config_.intrinsics.fy);
    float area;
    if (part == Part::Torso)
      area = 2.0f * model_.torsoHalfWidth * model_.partLength(part);
    else if (part == Part::Head)
      area = 3.14159f * model_.head * model_.head;
    else
      area = 2.0f * model_.partRadius(part) * model_.partLength(part);
    const float expected = area / footprint;
    diag_.support[k] = static_cast<float>(partPoints_[k]) / expected;
    ok[k] = diag_.support[k] >= config_.minSupport && partPoints_[k] >= 4;
  }
  auto any = [&](std::initializer_list<Part> parts) {
    for (Part p : parts)
      if (ok[static_cast<std::size_t>(p)]) return true;
    return false;
  };
  std::array<bool, kJointCount> supported{};
  supported[idx(J::HipCenter)] = supported[idx(J::Spine)] = supported[idx(J::ShoulderCenter)] =
      any({Part::Torso});
  supported[idx(J::Head)] = any({Part::Head});
  supported[idx(J::ShoulderLeft)] = any({Part::Torso, Part::UpperArmL});
  supported[idx(J::ElbowLeft)] = any({Part::UpperArmL, Part::ForearmL});
  supported[idx(J::WristLeft)] = supported[idx(J::HandLeft)] = any({Part::ForearmL});
  supported[idx(J::ShoulderRight)] = any({Part::Torso, Part::UpperArmR});
  supported[idx(J::ElbowRight)] = any({Part::UpperArmR, Part::ForearmR});
  supported[idx(J::WristRight)] = supported[idx(J::HandRight)] = any({Part::ForearmR});
  supported[idx(J::HipLeft)] = any({Part::Torso, Part::ThighL});
  supported[idx(J::KneeLeft)] = any({Part::ThighL, Part::ShinL});
  supported[idx(J::AnkleLeft)] = any({Part::ShinL, Part::FootL});
  supported[idx(J::FootLeft)] = any({Part::FootL});
  supported[idx(J::HipRight)] = any({Part::Torso, Part::ThighR});
  supported[idx(J::KneeRight)] = any({Part::ThighR, Part::ShinR});
  supported[idx(J::AnkleRight)] = any({Part::ShinR, Part::FootR});
  supported[idx(J::FootRight)] = any({Part::FootR});
  // Seen: the joint's part is what the sensor sees there, by the observed depth against the
  // model's rendered surface (visibility.hpp), over the same neighbourhood as the tracker's grid
  // covers of about 4 pixels.
  view_.drawBody(model_, joint_, up_, left_, fwd_);
  const int reach = std::max(1, 4 / seg_.stride());
  view_.partAgreement(seg_, config_.agreement, 8, partShown_);  // 8 cells: a hand's worth
  // A limb cut by the edge of the view: the joints past where it leaves the view are not seen,
  // wherever the model puts them (the model's hand inside the view, on a forearm whose points run
  // to the image's edge, is a guess).
  const std::array<bool, kJointCount> cut = cutByTheView(reach);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto ev = view_.evidence(joint_[j], model_.jointDepth(j), kJointParts[j],
                                   kJointParts[j] & kLegOverlap, seg_, reach, config_.agreement);
    const bool shown = !cut[j] && ev.agree >= 2 && ev.agree >= ev.disagree + ev.covered;
    out_.state[j] = supported[j] && shown ? TrackingState::Tracked : TrackingState::Inferred;
    out_.position[j] =
        Vec3(-joint_[j].x(), -joint_[j].y(), joint_[j].z());  // camera -> skeleton space
  }
}

std::array<bool, kJointCount> BodyTracker::cutByTheView(int margin) const noexcept {
  // The limb parts that person cells on the grid's edge belong to (nearest part, the torso and
  // head included so that their cells are not given to a limb).
  std::array<bool, kPartCount> partCut{};
  const int w = seg_.gridWidth(), h = seg_.gridHeight();
  auto mark = [&](int x, int y) {
    const std::int32_t cell = y * w + x;
    if (!seg_.isPerson(cell)) return;
    const Vec3& p = seg_.point(cell);
    float best = config_.outlierM;
    std::size_t nearest = kPartCount;
    for (std::size_t k = 0; k < kPartCount; ++k) {
      const float d = partDistance(k, p);
      if (d < best) {
        best = d;
        nearest = k;
      }
    }
    if (nearest < kPartCount) partCut[nearest] = true;
  };
  for (int x = 0; x < w; ++x) {
    mark(x, 0);
    mark(x, h - 1);
  }
  for (int y = 1; y + 1 < h; ++y) {
    mark(0, y);
    mark(w - 1, y);
  }
  // Along each limb (root, middle, end, tip joints; its parts from root to tip), a cut part hides
  // the joints beyond its root, unless the model too takes the limb out of the view (its tip
  // outside) and the joint lies well inside it: then the joint is judged on the depth as any other.
  std::array<bool, kJointCount> cut{};
  for (const LimbParts& l : kLimbParts) {
    const bool modelLeaves = !view_.inView(joint_[idx(l.joints[3])], 0);
    for (std::size_t s = 0; s < l.parts.size(); ++s) {
      if (!partCut[static_cast<std::size_t>(l.parts[s])]) continue;
      for (std::size_t i = l.first[s]; i < 4; ++i) {
        const std::size_t j = idx(l.joints[i]);
        if (!(modelLeaves && view_.inView(joint_[j], margin))) cut[j] = true;
      }
    }
  }
  return cut;
}

void BodyTracker::learnWidth() noexcept {
  // The torso's half-width: 1.7 standard deviations of its points across the spine (an evenly
  // seen width w has sd w / sqrt(12); its half-width is sqrt(3) sd), averaged over the first
  // frames.
  double s = 0, s2 = 0;
  std::size_t n = 0;
  const Vec3 c = joint_[idx(J::Spine)];
  for (std::size_t i = 0; i < count_; ++i) {
    if (part_[i] != static_cast<std::int8_t>(Part::Torso)) continue;
    const double l = static_cast<double>((points_[i] - c).dot(left_));
    s += l;
    s2 += l * l;
    ++n;
  }
  if (n < kMinTorsoPoints) return;
  const double mean = s / static_cast<double>(n);
  const double sd = std::sqrt(std::max(0.0, s2 / static_cast<double>(n) - mean * mean));
  widthSum_ += static_cast<float>(std::sqrt(3.0) * sd);
  ++widthFrames_;
}

bool BodyTracker::insideView(const Vec3& p) const noexcept {
  // At least two grid cells inside the image (cells at the edge may be the cut-off body).
  if (p.z() <= 0.1f) return false;
  const Intrinsics& in = config_.intrinsics;
  const float margin = 2.0f * static_cast<float>(seg_.stride());
  const float u = in.fx * p.x() / p.z() + in.cx, v = in.fy * p.y() / p.z() + in.cy;
  return u >= margin && v >= margin && u < static_cast<float>(in.width) - margin &&
         v < static_cast<float>(in.height) - margin;
}

void BodyTracker::learnArmLength() noexcept {
  // Each arm seen straight and whole (both segments well supported, its points close to one line
  // from the shoulder) gives one sample: the farthest of its points along that line (the
  // fingertips) from the shoulder joint, against the model's shoulder-to-fingertip length
  // (upper arm + forearm + the whole hand, Winter's 0.108 H = twice the wrist-to-palm length).
  const float modelReach = model_.upperArm + model_.forearm + 2.0f * model_.hand;
  for (const bool left : {true, false}) {
    const Part upper = left ? Part::UpperArmL : Part::UpperArmR;
    const Part lower = left ? Part::ForearmL : Part::ForearmR;
    if (diag_.support[static_cast<std::size_t>(upper)] < 0.5f ||
        diag_.support[static_cast<std::size_t>(lower)] < 0.5f)
      continue;
    const Vec3 s = joint_[idx(left ? J::ShoulderLeft : J::ShoulderRight)];
    // Straight by the fit too: the elbow bent under 20 degrees (a bent arm's points lie close to
    // the shoulder-to-centre line as well when the bend is in the view's plane: the "goal post").
    const Vec3 elbow = joint_[idx(left ? J::ElbowLeft : J::ElbowRight)];
    const Vec3 wrist = joint_[idx(left ? J::WristLeft : J::WristRight)];
    if ((elbow - s).normalized().dot((wrist - elbow).normalized()) < 0.94f) continue;
    // The fingertips within the view: a hand beyond the image's edge (raised overhead) is cut off,
    // and its farthest point is not the fingertips.
    if (!insideView(wrist + (wrist - elbow).normalized() * (2.0f * model_.hand))) continue;
    const auto pu = static_cast<std::int8_t>(upper), pl = static_cast<std::int8_t>(lower);
    Vec3 centre = Vec3::Zero();
    std::size_t n = 0;
    for (std::size_t i = 0; i < count_; ++i) {
      if (part_[i] != pu && part_[i] != pl) continue;
      centre += points_[i];
      ++n;
    }
    if (n < 20) continue;
    const Vec3 u = (centre / static_cast<float>(n) - s).normalized();
    float far = 0, perpSum = 0;
    for (std::size_t i = 0; i < count_; ++i) {
      if (part_[i] != pu && part_[i] != pl) continue;
      const Vec3 q = points_[i] - s;
      const float t = q.dot(u);
      const float perp = (q - t * u).norm();
      perpSum += perp;
      if (perp < 2.5f * model_.upperArmRadius) far = std::max(far, t);
    }
    // Straight: the points stay within about an arm's girth of the line (a bent elbow puts the
    // forearm's points well off the shoulder-to-centre line).
    if (perpSum / static_cast<float>(n) > 2.0f * model_.upperArmRadius) continue;
    if (armSampleCount_ < armSamples_.size()) armSamples_[armSampleCount_++] = far / modelReach;
  }
}

// No person cell on the grid's top or bottom two rows: neither the head nor the feet are cut off
// by the image's edge.
bool BodyTracker::wholePersonInView() const noexcept {
  const int gw = seg_.gridWidth(), gh = seg_.gridHeight();
  for (const std::int32_t c : seg_.personCells()) {
    const int row = c / gw;
    if (row < 2 || row >= gh - 2) return false;
  }
  return true;
}

bool BodyTracker::initialise() noexcept {
  if (count_ < 50) return false;
  const Vec3 up = seg_.up();
  // The head's top: the highest point near the body's vertical axis (raised hands beside the head
  // do not count); across the view means orthogonal to up and to the line of sight.
  Vec3 centre = Vec3::Zero();
  for (std::size_t i = 0; i < count_; ++i) centre += points_[i];
  centre /= static_cast<float>(count_);
  const Vec3 across = up.cross(centre).normalized();
  const float axis = across.dot(centre);
  float top = -1e9f, low = 1e9f, topAbove = -1e9f, lowAbove = 1e9f;
  for (std::size_t i = 0; i < count_; ++i) {
    const float h = up.dot(points_[i]);
    if (std::fabs(across.dot(points_[i]) - axis) < 0.08f) top = std::max(top, h);
    low = std::min(low, h);
    if (seg_.floorFound()) {
      const float f = seg_.heightAboveFloor(points_[i]);
      if (std::fabs(across.dot(points_[i]) - axis) < 0.08f) topAbove = std::max(topAbove, f);
      lowAbove = std::min(lowAbove, f);
    }
  }
  if (top < -1e8f) return false;
  if (!haveModel_) {
    // Stature: the head's top above the floor when the person stands on a visible floor; else,
    // when the whole person is in view (depth whose background was removed has no floor), the
    // head's top above the soles, the person's lowest point; else a typical adult's (1.70 m),
    // placed from the top of the head. A person cut off at the hips or thighs (a desk, a depth
    // cut) spans under 1.3 m, less than the shortest adult standing, and is not measured.
    float stature = 1.70f;
    if (seg_.floorFound() && lowAbove < 0.25f && topAbove > 1.0f) {
      stature = std::clamp(topAbove + 0.01f, 1.0f, 2.2f);
    } else if (!seg_.floorFound() && wholePersonInView() && top - low > 1.3f) {
      stature = std::clamp(top - low + 0.01f, 1.0f, 2.2f);
    }
    model_ = bodyModelForStature(stature);
    widthSum_ = 0;
    widthFrames_ = 0;
    armSampleCount_ = 0;
    armScale_ = 1.0f;
    diag_.armScale = 1.0f;
    haveModel_ = true;
    framesSinceInit_ = 0;
  }
  diag_.statureM = model_.stature;
  // Torso: the points between 0.55 and 0.8 of the stature below the head top give its centre.
  const float hc = top - (model_.stature - model_.hipCentreHeight);
  Vec3 mean = Vec3::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    const float h = up.dot(points_[i]);
    if (h > top - 0.45f * model_.stature && h < top - 0.2f * model_.stature) {
      mean += points_[i] + points_[i].normalized() * kFrontHalfMean * model_.torsoHalfDepth;
      ++n;
    }
  }
  if (n < kMinTorsoPoints) return false;
  mean /= static_cast<float>(n);
  up_ = up;
  left_ = orthogonalised(Vec3(1, 0, 0), up_);
  // The turn from the two shins (standing, they are apart): the points between 0.12 and 0.28 of
  // the stature above the feet, split across their main horizontal direction; the line between
  // the two halves' axes is the person's left-right line.
  {
    const float feet = top - model_.stature;
    Vec3 c = Vec3::Zero();
    std::size_t m = 0;
    Mat3 cov = Mat3::Zero();
    for (std::size_t i = 0; i < count_; ++i) {
      const float h = up.dot(points_[i]) - feet;
      if (h < 0.12f * model_.stature || h > 0.28f * model_.stature) continue;
      c += points_[i];
      ++m;
    }
    if (m >= 20) {
      c /= static_cast<float>(m);
      const Mat3 flat = Mat3::Identity() - up * up.transpose();
      for (std::size_t i = 0; i < count_; ++i) {
        const float h = up.dot(points_[i]) - feet;
        if (h < 0.12f * model_.stature || h > 0.28f * model_.stature) continue;
        const Vec3 d = flat * (points_[i] - c);
        cov += d * d.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
      const Vec3 e = eig.eigenvectors().col(2);
      Vec3 a = Vec3::Zero(), b = Vec3::Zero();
      std::size_t na = 0, nb = 0;
      const float shift = kFrontHalfMean * model_.shinRadius;
      for (std::size_t i = 0; i < count_; ++i) {
        const float h = up.dot(points_[i]) - feet;
        if (h < 0.12f * model_.stature || h > 0.28f * model_.stature) continue;
        const Vec3 q = points_[i] + points_[i].normalized() * shift;
        if ((points_[i] - c).dot(e) > 0) {
          a += q;
          ++na;
        } else {
          b += q;
          ++nb;
        }
      }
      if (na >= 8 && nb >= 8) {
        Vec3 lr = a / static_cast<float>(na) - b / static_cast<float>(nb);
        lr -= up * up.dot(lr);
        if (lr.norm() > 0.08f) {
          lr.normalize();
          if (lr.cross(up).dot(-c) < 0) lr = -lr;  // facing the sensor
          left_ = lr;
        }
      }
    }
  }
  fwd_ = left_.cross(up_);
  joint_[idx(J::HipCenter)] = mean + up_ * (hc - up_.dot(mean));
  placeTorsoJoints();
  const Mat3 r = (Mat3() << left_, up_, fwd_).finished();
  // The standing pose: arms down, a little away from the body; legs straight down.
  const float c10 = 0.985f, s10 = 0.174f;
  localDir_.fill(Vec3(0, -1, 0));
  localDir_[idx(J::ElbowLeft)] = localDir_[idx(J::WristLeft)] = Vec3(s10, -c10, 0);
  localDir_[idx(J::ElbowRight)] = localDir_[idx(J::WristRight)] = Vec3(-s10, -c10, 0);
  auto hang = [&](std::size_t root, std::size_t mid, std::size_t end, std::size_t tip, float l1,
                  float l2, float l3, bool arm) {
    joint_[mid] = joint_[root] + r * localDir_[mid] * l1;
    joint_[end] = joint_[mid] + r * localDir_[end] * l2;
    joint_[tip] = arm ? Vec3(joint_[end] + r * localDir_[end] * l3)
                      : Vec3(joint_[end] + (fwd_ * 0.966f - up_ * 0.259f).normalized() * l3);
  };
  hang(idx(J::ShoulderLeft), idx(J::ElbowLeft), idx(J::WristLeft), idx(J::HandLeft),
       model_.upperArm, model_.forearm, model_.hand, true);
  hang(idx(J::ShoulderRight), idx(J::ElbowRight), idx(J::WristRight), idx(J::HandRight),
       model_.upperArm, model_.forearm, model_.hand, true);
  hang(idx(J::HipLeft), idx(J::KneeLeft), idx(J::AnkleLeft), idx(J::FootLeft), model_.thigh,
       model_.shin, model_.foot, false);
  hang(idx(J::HipRight), idx(J::KneeRight), idx(J::AnkleRight), idx(J::FootRight), model_.thigh,
       model_.shin, model_.foot, false);
  joint_[idx(J::Head)] = joint_[idx(J::ShoulderCenter)] + up_ * model_.neck;
  // Limbs towards the geodesic extrema (raised or stretched limbs).
  geodesicExtrema();
  pointLimbsAtExtrema();
  // The torso points' centre relative to HipCenter, in the torso frame, from this placement.
  assign();
  Vec3 m = Vec3::Zero();
  std::size_t k = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (part_[i] != static_cast<std::int8_t>(Part::Torso)) continue;
    m += points_[i] + points_[i].normalized() * kFrontHalfMean * model_.torsoHalfDepth;
    ++k;
  }
  if (k < kMinTorsoPoints) return false;
  m /= static_cast<float>(k);
  torsoOffset_ = r.transpose() * (m - joint_[idx(J::HipCenter)]);
  tracking_ = true;
  ++diag_.reinitialisations;
  diag_.reinitialised = true;
  return true;
}

// Plagemann et al. (ICRA 2010): geodesic distances over the surface graph from the body's centre;
// the farthest cell is an extremum; it joins the sources and the next farthest is found. Here on
// the person's grid cells, 4-neighbours joined when their depths differ by less than 10 cm.
void BodyTracker::geodesicExtrema() noexcept {
  extremaCount_ = 0;
  const int w = seg_.gridWidth(), h = seg_.gridHeight();
  const auto cells = seg_.personCells();
  if (cells.empty()) return;
  constexpr float kInf = 1e30f;
  for (std::int32_t c : cells) {
    geo_[static_cast<std::size_t>(c)] = kInf;
    heapPos_[static_cast<std::size_t>(c)] = -1;
  }
  // The graph's edges, once for all passes: per person cell the surface step to its left, right,
  // upper and lower neighbour, infinite where that is no person cell (or off the grid). A step is
  // the same length from either end (the difference negated), so each is computed once.
  const auto edge = [this](std::int32_t c, int dir) -> float& {
    return edge_[4 * static_cast<std::size_t>(c) + static_cast<std::size_t>(dir)];
  };
  const auto hop = [this](std::int32_t c, int dir) -> std::uint8_t& {
    return hop_[4 * static_cast<std::size_t>(c) + static_cast<std::size_t>(dir)];
  };
  for (std::int32_t c : cells)
    for (int dir = 0; dir < 4; ++dir) {
      edge(c, dir) = std::numeric_limits<float>::infinity();
      hop(c, dir) = 1;
    }
  for (std::int32_t c : cells) {
    const std::int32_t x = c % w, y = c / w;
    const Vec3& p = seg_.point(c);
    if (x + 1 < w && seg_.isPerson(c + 1)) {
      const float step = (seg_.point(c + 1) - p).norm();
      edge(c, 1) = step;
      edge(c + 1, 0) = step;
    }
    if (y + 1 < h && seg_.isPerson(c + w)) {
      const float step = (seg_.point(c + w) - p).norm();
      edge(c, 3) = step;
      edge(c + w, 2) = step;
    }
  }
  const std::int32_t offset[4] = {-1, 1, -w, w};
  constexpr float kMaxStep = 0.10f;  // a longer step crosses a depth jump: no edge
  // Pieces of the surface that no step joins (an arm cut off by the sensor's missing pixels at the
  // shoulder, which the segmentation joined across the gap: SegmentationOptions::bridgePx) are
  // joined by a step across the gap, to the person cell beyond it. Only between pieces: within one
  // piece a step across a gap (a hand in front of the chest, outlined by missing pixels) would be a
  // shortcut that the surface does not have.
  std::int32_t pieces = 0;
  for (std::int32_t c : cells) piece_[static_cast<std::size_t>(c)] = -1;
  for (std::int32_t c : cells) {
    if (piece_[static_cast<std::size_t>(c)] >= 0) continue;
    std::size_t top = 0;
    stack_[top++] = c;
    piece_[static_cast<std::size_t>(c)] = pieces;
    while (top) {
      const std::int32_t q = stack_[--top];
      for (int dir = 0; dir < 4; ++dir) {
        if (!(edge(q, dir) <= kMaxStep)) continue;
        const std::int32_t n = q + offset[dir];
        if (piece_[static_cast<std::size_t>(n)] >= 0) continue;
        piece_[static_cast<std::size_t>(n)] = pieces;
        stack_[top++] = n;
      }
    }
    ++pieces;
  }
  // The main piece (the most cells) and each piece's size: only a piece of at least a twentieth of
  // the body (an arm; not a few stray cells, which would join other pieces as stepping stones)
  // joins, and only to the main piece.
  std::int32_t main = 0;
  if (pieces > 1) {
    const auto np = static_cast<std::size_t>(pieces);
    for (std::size_t k = 0; k < np; ++k) pieceSize_[k] = 0;
    for (std::int32_t c : cells)
      ++pieceSize_[static_cast<std::size_t>(piece_[static_cast<std::size_t>(c)])];
    for (std::size_t k = 1; k < np; ++k)
      if (pieceSize_[k] > pieceSize_[static_cast<std::size_t>(main)])
        main = static_cast<std::int32_t>(k);
  }
  const std::size_t minPiece = cells.size() / 20;
  auto joins = [&](std::int32_t a, std::int32_t b) {
    const std::int32_t pa = piece_[static_cast<std::size_t>(a)],
                       pb = piece_[static_cast<std::size_t>(b)];
    if (pa == pb || (pa != main && pb != main)) return false;
    return pieceSize_[static_cast<std::size_t>(pa == main ? pb : pa)] >= minPiece;
  };
  if (pieces > 1) {
    const int gap = std::min(
        254, std::max(1, (config_.segmentation.bridgePx + seg_.stride() - 1) / seg_.stride()));
    for (std::int32_t c : cells) {
      const std::int32_t x = c % w, y = c / w;
      const Vec3& p = seg_.point(c);
      for (const int dir : {1, 3}) {
        if (edge(c, dir) <= kMaxStep) continue;
        const std::int32_t dx = dir == 1 ? 1 : 0, dy = dir == 3 ? 1 : 0;
        for (int k = 2; k <= gap + 1; ++k) {
          const std::int32_t nx = x + dx * k, ny = y + dy * k;
          if (nx >= w || ny >= h) break;
          const std::int32_t n = ny * w + nx;
          if (seg_.isPerson(n)) {
            const float step = (seg_.point(n) - p).norm();
            if (joins(c, n) && step <= kMaxStep && !(edge(n, dir - 1) <= kMaxStep)) {
              edge(c, dir) = step;
              edge(n, dir - 1) = step;
              hop(c, dir) = hop(n, dir - 1) = static_cast<std::uint8_t>(k);
            }
            break;
          }
          if (seg_.point(n).z() > 0) break;  // not a gap: some other surface
        }
      }
    }
  }
  // Source: the person cell nearest to the Spine joint's image position.
  const Vec3 spine = joint_[idx(J::Spine)];
  std::int32_t source = cells[0];
  float bestD = kInf;
  for (std::int32_t c : cells) {
    const float d = (seg_.point(c) - spine).squaredNorm();
    if (d < bestD) {
      bestD = d;
      source = c;
    }
  }
  // A 4-ary heap (half the levels of a binary one) of (distance, cell) with each cell's place in it
  // (decrease-key); the distance is kept in the entry (it equals geo_ of the cell) so that sifting
  // reads the heap alone. Cells of equal distance may leave it in another order than from a binary
  // heap; the distances found do not depend on that order (each is its neighbours' least sum).
  std::size_t heapSize = 0;
  auto place = [&](std::size_t i, const HeapEntry& e) {
    heap_[i] = e;
    heapPos_[static_cast<std::size_t>(e.cell)] = static_cast<std::int32_t>(i);
  };
  auto siftUp = [&](std::size_t i) {
    const HeapEntry e = heap_[i];
    while (i > 0) {
      const std::size_t p = (i - 1) / 4;
      if (!(e.key < heap_[p].key)) break;
      place(i, heap_[p]);
      i = p;
    }
    place(i, e);
  };
  auto siftDown = [&](std::size_t i) {
    const HeapEntry e = heap_[i];
    for (;;) {
      const std::size_t first = 4 * i + 1;
      if (first >= heapSize) break;
      std::size_t l = first;
      for (std::size_t j = first + 1; j < std::min(first + 4, heapSize); ++j)
        if (heap_[j].key < heap_[l].key) l = j;
      if (!(heap_[l].key < e.key)) break;
      place(i, heap_[l]);
      i = l;
    }
    place(i, e);
  };
  auto run = [&](std::int32_t from) {
    geo_[static_cast<std::size_t>(from)] = 0;
    heapSize = 0;
    place(heapSize++, {0.0f, from});
    while (heapSize) {
      const std::int32_t c = heap_[0].cell;
      heapPos_[static_cast<std::size_t>(c)] = -1;
      --heapSize;
      if (heapSize) {
        place(0, heap_[heapSize]);
        siftDown(0);
      }
      for (int dir = 0; dir < 4; ++dir) {
        const float step = edge(c, dir);
        if (step > kMaxStep) continue;  // no neighbour there, or across a depth jump
        const std::int32_t k = c + offset[dir] * hop(c, dir);
        const float nd = geo_[static_cast<std::size_t>(c)] + step;
        if (nd >= geo_[static_cast<std::size_t>(k)]) continue;
        geo_[static_cast<std::size_t>(k)] = nd;
        const std::int32_t pos = heapPos_[static_cast<std::size_t>(k)];
        if (pos < 0) {
          place(heapSize++, {nd, k});
          siftUp(heapSize - 1);
        } else {
          heap_[static_cast<std::size_t>(pos)].key = nd;
          siftUp(static_cast<std::size_t>(pos));
        }
      }
    }
  };
  run(source);
  for (std::size_t e = 0; e < 5; ++e) {
    float far = 0;
    std::int32_t at = -1;
    for (std::int32_t c : cells) {
      const float g = geo_[static_cast<std::size_t>(c)];
      if (g < kInf && g > far) {
        far = g;
        at = c;
      }
    }
    // An extremum is at least a forearm's length of surface away from everything found so far.
    if (at < 0 || far < 0.25f * model_.stature) break;
    extrema_[extremaCount_++] = seg_.point(at);
    run(at);
  }
}

void BodyTracker::pointLimbsAtExtrema() noexcept {
  const Mat3 r = (Mat3() << left_, up_, fwd_).finished();
  const Vec3 hc = joint_[idx(J::HipCenter)];
  const float shoulderH = model_.spineLower + model_.spineUpper;
  for (std::size_t e = 0; e < extremaCount_; ++e) {
    const Vec3 local = r.transpose() * (extrema_[e] - hc);
    const float lateral = local.x(), height = local.y();
    // The head: above the shoulders, near the spine's line.
    if (height > shoulderH && std::fabs(lateral) < model_.shoulderHalf) continue;
    const bool leftSide = lateral > 0;
    // Hands reach no lower than about 0.3 H under HipCenter standing; feet lie far below it.
    if (height > -0.3f * model_.stature) {
      const std::size_t sh = leftSide ? idx(J::ShoulderLeft) : idx(J::ShoulderRight);
      const Vec3 d = extrema_[e] - joint_[sh];
      if (d.norm() < 0.1f || d.norm() > model_.upperArm + model_.forearm + model_.hand + 0.1f)
        continue;
      const Vec3 dl = r.transpose() * d.normalized();
      const std::size_t el = sh + 1;
      localDir_[el] = localDir_[el + 1] = dl;
      joint_[el] = joint_[sh] + r * dl * model_.upperArm;
      joint_[el + 1] = joint_[el] + r * dl * model_.forearm;
      joint_[el + 2] = joint_[el + 1] + r * dl * model_.hand;
    } else {
      const std::size_t hip = leftSide ? idx(J::HipLeft) : idx(J::HipRight);
      const Vec3 d = extrema_[e] - joint_[hip];
      if (d.norm() < 0.2f || d.norm() > model_.thigh + model_.shin + 0.15f) continue;
      const Vec3 dl = r.transpose() * d.normalized();
      const std::size_t kn = hip + 1;
      localDir_[kn] = localDir_[kn + 1] = dl;
      joint_[kn] = joint_[hip] + r * dl * model_.thigh;
      joint_[kn + 1] = joint_[kn] + r * dl * model_.shin;
      joint_[kn + 2] = joint_[kn + 1] + (fwd_ * 0.966f - up_ * 0.259f).normalized() * model_.foot;
    }
  }
}

namespace {

struct Chain {
  Part upper, lower;
  J root, mid, end, tip;
  bool arm;
};
constexpr std::array<Chain, 4> kChains = {{
    {Part::UpperArmL, Part::ForearmL, J::ShoulderLeft, J::ElbowLeft, J::WristLeft, J::HandLeft,
     true},
    {Part::UpperArmR, Part::ForearmR, J::ShoulderRight, J::ElbowRight, J::WristRight, J::HandRight,
     true},
    {Part::ThighL, Part::ShinL, J::HipLeft, J::KneeLeft, J::AnkleLeft, J::FootLeft, false},
    {Part::ThighR, Part::ShinR, J::HipRight, J::KneeRight, J::AnkleRight, J::FootRight, false},
}};

}  // namespace

void BodyTracker::recoverLimbs() noexcept {
  // A limb that lost its points (a fast arm, a leg fitted into the other) does not come back by
  // local fitting: its far end is searched for afresh among the geodesic extrema of the body's
  // surface (Plagemann et al.), as on re-initialisation, but limb by limb, and a new placement is
  // taken only where it explains clearly more of the depth than the current one.
  // Weak: too few of its points, or its drawn surface mostly contradicted by the depth in the
  // last frame (fitted into free space or onto another surface; visibility.hpp).
  auto lost = [&](const Chain& c) {
    const auto u = static_cast<std::size_t>(c.upper), l = static_cast<std::size_t>(c.lower);
    return diag_.support[u] < config_.recoverSupport || diag_.support[l] < config_.recoverSupport ||
           partShown_[u] < config_.recoverShown || partShown_[l] < config_.recoverShown;
  };
  bool weak = false;
  for (const Chain& c : kChains) weak = weak || lost(c);
  // Searching costs a few geodesic passes: a limb that stays weak (hidden behind the body) is
  // searched for every other frame, not every frame.
  if (!weak || (recoverTick_++ & 1u) != 0) return;
  assign();
  geodesicExtrema();
  for (std::size_t k = 0; k < kChains.size(); ++k) {
    const Chain& c = kChains[k];
    if (lost(c)) recoverChain(k);
  }
}

bool BodyTracker::recoverChain(std::size_t chain) noexcept {
  const Chain& c = kChains[chain];
  const std::size_t root = idx(c.root), mid = idx(c.mid), end = idx(c.end), tip = idx(c.tip);
  const float l1 = model_.partLength(c.upper);
  const float l2 = c.arm ? model_.forearm : model_.shin;
  const float r1 = model_.partRadius(c.upper), r2 = model_.partRadius(c.lower);
  const Vec3 s = joint_[root];
  // Far end beyond the last joint on the surface: the fingertips (a whole hand, 2x the wrist to
  // palm-centre length) or the sole under the ankle.
  const float beyond = c.arm ? 2.0f * model_.hand : 0.6f * model_.foot;
  const float reach = l1 + l2 + beyond + 0.05f;
  // The points within reach and their distance to the rest of the body (the other parts).
  const auto upper = static_cast<std::int8_t>(c.upper), lower = static_cast<std::int8_t>(c.lower);
  nearCount_ = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if ((points_[i] - s).squaredNorm() > reach * reach) continue;
    float other = 1e9f;
    if (part_[i] >= 0 && part_[i] != upper && part_[i] != lower) {
      other = dist_[i];
    } else {
      for (std::size_t k = 0; k < kPartCount; ++k) {
        if (k == static_cast<std::size_t>(c.upper) || k == static_cast<std::size_t>(c.lower))
          continue;
        other = std::min(other, partDistance(k, points_[i]));
      }
    }
    near_[nearCount_] = static_cast<std::int32_t>(i);
    nearOther_[nearCount_++] = other;
  }
  constexpr float kNear = 0.03f;  // a point within 3 cm of a limb's surface is explained by it
  auto score = [&](const Vec3& m, const Vec3& e, const Vec3& t) {
    // The model's lower part spans the elbow to the hand, the knee to the ankle.
    const CapsuleShape upperCapsule = capsuleShape(s, m, r1);
    const CapsuleShape lowerCapsule = capsuleShape(m, c.arm ? t : e, r2);
    std::size_t n = 0;
    for (std::size_t q = 0; q < nearCount_; ++q) {
      if (nearOther_[q] < kNear) continue;  // the torso's, the other limbs'
      const Vec3& p = points_[static_cast<std::size_t>(near_[q])];
      const float d = std::min(capsuleDistance(upperCapsule, p.x(), p.y(), p.z()),
                               capsuleDistance(lowerCapsule, p.x(), p.y(), p.z()));
      n += d < kNear;
    }
    return static_cast<float>(n);
  };
  const Vec3 footDir = (fwd_ * 0.966f - up_ * 0.259f).normalized();
  auto tipOf = [&](const Vec3& m, const Vec3& e) {
    return c.arm ? Vec3(e + (e - m).normalized() * model_.hand) : Vec3(e + footDir * model_.foot);
  };
  const float current = score(joint_[mid], joint_[end], joint_[tip]);
  float best = current + std::max(8.0f, 0.25f * std::fabs(current));  // clearly better
  bool found = false;
  Vec3 bestM = Vec3::Zero(), bestE = Vec3::Zero();
  const Mat3 r = (Mat3() << left_, up_, fwd_).finished();
  for (std::size_t x = 0; x < extremaCount_; ++x) {
    // The surface point lies a limb's radius in front of the axis, along the view ray.
    const Vec3 ext = extrema_[x] + extrema_[x].normalized() * r2;
    const Vec3 d = ext - s;
    const float dn = d.norm();
    if (dn > reach || dn < 0.1f) continue;
    // Of the other limbs' extrema: skip ones that lie on another part already (hands on hips).
    float other = 1e9f;
    for (std::size_t k = 0; k < kPartCount; ++k) {
      if (k == static_cast<std::size_t>(c.upper) || k == static_cast<std::size_t>(c.lower))
        continue;
      other = std::min(other, partDistance(k, extrema_[x]));
    }
    if (other < kNear) continue;
    // The last joint (wrist, ankle) a far end's length back towards the root.
    const Vec3 u = d / dn;
    const float de = std::clamp(dn - beyond, 0.05f, l1 + l2 - 1e-3f);
    const Vec3 e = s + u * de;
    // The middle joint on the circle of points l1 from the root and l2 from the end (two-bone
    // inverse kinematics); the bend's direction is tried every 45 degrees and scored on the depth.
    const float a = (l1 * l1 - l2 * l2 + de * de) / (2.0f * de);
    const float h = std::sqrt(std::max(0.0f, l1 * l1 - a * a));
    const Vec3 b1 = orthogonalised(c.arm ? Vec3(-up_) : Vec3(fwd_), u);
    const Vec3 b2 = u.cross(b1);
    for (int k = 0; k < 8; ++k) {
      const float ang = static_cast<float>(k) * 0.7853982f;
      const Vec3 m = s + u * a + (b1 * std::cos(ang) + b2 * std::sin(ang)) * h;
      if (!c.arm) {
        // A knee bends backwards only: the shin's direction against the thigh's forward side;
        // the thigh rises no higher than the hip's flexion allows.
        const Vec3 thigh = (m - s).normalized(), shin = (e - m).normalized();
        if (shin.dot(orthogonalised(fwd_, thigh)) > 0.26f || thigh.dot(-up_) < kMinThighDown)
          continue;
      }
      const float sc = score(m, e, tipOf(m, e));
      if (sc > best) {
        best = sc;
        bestM = m;
        bestE = e;
        found = true;
      }
    }
  }
  if (!found) return false;
  // The points near the new limb may be another part's surface that its own model does not quite
  // reach (an arm laid across the chest takes the chest's points): the new placement is taken only
  // when the whole body drawn with it agrees better with the measured depth, over the image region
  // of both placements, than drawn with the current one (a real limb elsewhere left unexplained
  // counts against it).
  const std::array<Vec3, 3> was = {joint_[mid], joint_[end], joint_[tip]};
  const std::array<Vec3, 3> now = {bestM, bestE, tipOf(bestM, bestE)};
  GridBox region = gridBox(s, was, std::max(r1, r2));
  region.extend(gridBox(s, now, std::max(r1, r2)));
  const int before = depthAgreement(region);
  joint_[mid] = now[0];
  joint_[end] = now[1];
  joint_[tip] = now[2];
  if (depthAgreement(region) <= before) {
    joint_[mid] = was[0];
    joint_[end] = was[1];
    joint_[tip] = was[2];
    return false;
  }
  localDir_[mid] = r.transpose() * (bestM - s).normalized();
  localDir_[end] = r.transpose() * (bestE - bestM).normalized();
  return true;
}

BodyTracker::GridBox BodyTracker::gridBox(const Vec3& root, const std::array<Vec3, 3>& joints,
                                          float radius) const noexcept {
  GridBox box;
  const Intrinsics& in = config_.intrinsics;
  const float s = static_cast<float>(seg_.stride());
  auto add = [&](const Vec3& p) {
    if (p.z() <= 0.1f) return;
    const float u = (in.fx * p.x() / p.z() + in.cx) / s, v = (in.fy * p.y() / p.z() + in.cy) / s;
    const float ru = radius * in.fx / (p.z() * s), rv = radius * in.fy / (p.z() * s);
    box.x0 = std::min(box.x0, static_cast<int>(std::floor(u - ru)));
    box.y0 = std::min(box.y0, static_cast<int>(std::floor(v - rv)));
    box.x1 = std::max(box.x1, static_cast<int>(std::ceil(u + ru)));
    box.y1 = std::max(box.y1, static_cast<int>(std::ceil(v + rv)));
  };
  add(root);
  for (const Vec3& p : joints) add(p);
  box.x0 = std::max(box.x0, 0);
  box.y0 = std::max(box.y0, 0);
  box.x1 = std::min(box.x1, seg_.gridWidth() - 1);
  box.y1 = std::min(box.y1, seg_.gridHeight() - 1);
  return box;
}

int BodyTracker::depthAgreement(const GridBox& box) noexcept {
  // The body drawn as the sensor would see it (visibility.hpp: the same parts drawBody() draws,
  // here only those whose image reaches the box); per grid cell of the box: +1 where the
  // front-most model surface lies within the depth margin of a person point, -1 where it lies
  // off it or over no person (free space), -1 for a person point that no part covers.
  view_.clear();
  auto overlaps = [&](const GridBox& b) {
    return b.x0 <= box.x1 && box.x0 <= b.x1 && b.y0 <= box.y1 && box.y0 <= b.y1;
  };
  const Vec3 base = joint_[idx(J::HipCenter)] - up_ * model_.hipDrop;
  const Vec3 top = base + up_ * model_.partLength(Part::Torso);
  const float torsoR = std::max(model_.torsoHalfWidth, model_.torsoHalfDepth);
  if (overlaps(gridBox(base, {top, top, top}, torsoR)))
    view_.addEllipticCylinder(static_cast<std::int8_t>(Part::Torso), base, up_,
                              model_.partLength(Part::Torso), left_, model_.torsoHalfWidth, fwd_,
                              model_.torsoHalfDepth);
  const Vec3& head = joint_[idx(J::Head)];
  if (overlaps(gridBox(head, {head, head, head}, model_.head)))
    view_.addCapsule(static_cast<std::int8_t>(Part::Head), head, head, model_.head);
  for (std::size_t k = static_cast<std::size_t>(Part::Head) + 1; k < kPartCount; ++k) {
    const auto p = static_cast<Part>(k);
    const Vec3& a = joint_[idx(kPartAxis[k].a)];
    const Vec3& b = joint_[idx(kPartAxis[k].b)];
    if (overlaps(gridBox(a, {b, b, b}, model_.partRadius(p))))
      view_.addCapsule(static_cast<std::int8_t>(k), a, b, model_.partRadius(p));
  }
  int score = 0;
  const int w = seg_.gridWidth();
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const auto c = static_cast<std::int32_t>(y * w + x);
      const bool person = seg_.isPerson(c) && seg_.point(c).z() > 0;
      const auto cell = static_cast<std::size_t>(c);
      if (view_.frontPart(cell) == ModelDepth::kNone) {
        score -= person ? 1 : 0;
        continue;
      }
      const float z = seg_.point(c).z();
      score += person && std::fabs(z - view_.frontDepth(cell)) <= config_.agreement.at(z) ? 1 : -1;
    }
  }
  return score;
}

const Skeleton& BodyTracker::track(const DepthFrameView& frame,
                                   const std::optional<Vec3>& gravity) noexcept {
  diag_.reinitialised = false;
  out_.timestampUs = frame.timestampUs;
  std::optional<Vec3> up;
  if (gravity && gravity->norm() > 1.0f) {
    // Skeleton space -> camera frame (x, y negated); up is against gravity.
    Vec3 u = -Vec3(-gravity->x(), -gravity->y(), gravity->z()).normalized();
    if (u.y() > 0.5f) u = Vec3(-u.x(), -u.y(), u.z());  // it was given in the camera frame
    if (u.y() < -0.5f) up = u;
  }
  const bool found = seg_.segment(frame, up);
  diag_.personFound = found;
  diag_.maskCells = seg_.personCells().size();
  if (!found) {
    tracking_ = false;
    haveModel_ = false;  // whoever comes next is measured afresh
    diag_.pointsFitted = 0;
    diag_.statureM = 0;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      out_.position[j] = Vec3::Zero();
      out_.state[j] = TrackingState::NotTracked;
    }
    return out_;
  }
  // A frame whose person region suddenly shrinks to a fraction of what it was (the segmentation
  // kept only part of the body, split off by a depth jump) would pull the torso onto the part
  // that remains: the last pose is held, all Inferred, for a few frames; a lasting change (the
  // person sits, walks away, is partly occluded) is then taken as it is.
  const auto cellsNow = static_cast<float>(diag_.maskCells);
  if (tracking_ && areaMean_ > 0 && cellsNow < config_.partialArea * areaMean_ &&
      heldFrames_ < config_.partialHoldFrames) {
    ++heldFrames_;
    for (std::size_t j = 0; j < kJointCount; ++j) out_.state[j] = TrackingState::Inferred;
    return out_;
  }
  if (heldFrames_ > 0 || !tracking_) areaMean_ = cellsNow;
  heldFrames_ = 0;
  areaMean_ += 0.1f * (cellsNow - areaMean_);  // about the last 10 frames
  gatherPoints();
  diag_.pointsFitted = count_;
  if (!tracking_ && !initialise()) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      out_.position[j] = Vec3::Zero();
      out_.state[j] = TrackingState::NotTracked;
    }
    return out_;
  }
  bool lost = false;
  if (!diag_.reinitialised) recoverLimbs();
  for (int it = 0; it < config_.fitIterations + (diag_.reinitialised ? 2 : 0); ++it) {
    assign();
    if (!fitTorso()) {
      lost = true;
      break;
    }
    fitHead();
    fitChain(Part::UpperArmL, Part::ForearmL, idx(J::ShoulderLeft), idx(J::ElbowLeft),
             idx(J::WristLeft), idx(J::HandLeft), true);
    fitChain(Part::UpperArmR, Part::ForearmR, idx(J::ShoulderRight), idx(J::ElbowRight),
             idx(J::WristRight), idx(J::HandRight), true);
    fitChain(Part::ThighL, Part::ShinL, idx(J::HipLeft), idx(J::KneeLeft), idx(J::AnkleLeft),
             idx(J::FootLeft), false);
    fitChain(Part::ThighR, Part::ShinR, idx(J::HipRight), idx(J::KneeRight), idx(J::AnkleRight),
             idx(J::FootRight), false);
    fitFoot(Part::FootL, idx(J::KneeLeft), idx(J::AnkleLeft), idx(J::FootLeft));
    fitFoot(Part::FootR, idx(J::KneeRight), idx(J::AnkleRight), idx(J::FootRight));
  }
  assign();
  if (framesSinceInit_ < config_.learnFrames) {
    learnWidth();
    if (framesSinceInit_ + 1 == config_.learnFrames && widthFrames_ > 0) {
      model_.setTorsoHalfWidth(widthSum_ / static_cast<float>(widthFrames_));
    }
  }
  decideStates();
  if (framesSinceInit_ < config_.learnArmFrames) {
    learnArmLength();
    if (framesSinceInit_ + 1 == config_.learnArmFrames && armSampleCount_ >= 5) {
      // Robust median over the window; a measured arm beyond +-25 % of the proportional one is
      // taken as a failed measurement's bound, not as the person.
      std::nth_element(armSamples_.begin(),
                       armSamples_.begin() + static_cast<std::ptrdiff_t>(armSampleCount_ / 2),
                       armSamples_.begin() + static_cast<std::ptrdiff_t>(armSampleCount_));
      armScale_ = std::clamp(armSamples_[armSampleCount_ / 2], 0.75f, 1.25f);
      model_.upperArm *= armScale_;
      model_.forearm *= armScale_;
      model_.hand *= armScale_;
      diag_.armScale = armScale_;
    }
  }
  ++framesSinceInit_;
  if (lost || diag_.unexplainedFraction > config_.lostFraction) tracking_ = false;
  if (!tracking_) {
    // The pose of a lost fit is a guess: nothing is Tracked; the next frame starts afresh.
    for (std::size_t j = 0; j < kJointCount; ++j) out_.state[j] = TrackingState::Inferred;
  }
  return out_;
}

}  // namespace tandem::tracking
