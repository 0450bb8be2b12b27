// The fitting half of the body tracker (body_tracker.hpp): per frame, the person's points are
// assigned to the nearest body part and each part is fitted to its points (torso, head, limbs,
// feet); the joints' states follow what the sensor sees. The search half, for when the fit has
// nothing to start from or lost a limb, is body_tracker_search.cpp.

#include "core/tracking/body_tracker.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "body_tracker_parts.hpp"

namespace tandem::tracking {

using namespace detail;

BodyTracker::BodyTracker(const TrackerConfig& config)
    : config_(config), smoother_(config.smoothing) {}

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
  statureMeasured_ = false;
  outsideFrames_ = 0;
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
  lastFinite_ = zeroJoints();
  smoother_.reset();
}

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
  const std::array<Vec3, kJointCount> reported =
      config_.joints == JointDefinition::KinectSdk ? sdkJoints(joint_, model_, left_, up_, fwd_)
                                                   : joint_;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto ev = view_.evidence(joint_[j], model_.jointDepth(j), kJointParts[j],
                                   kJointParts[j] & kLegOverlap, seg_, reach, config_.agreement);
    const bool shown = !cut[j] && ev.agree >= 2 && ev.agree >= ev.disagree + ev.covered;
    out_.state[j] = supported[j] && shown ? TrackingState::Tracked : TrackingState::Inferred;
    out_.position[j] =
        Vec3(-reported[j].x(), -reported[j].y(), reported[j].z());  // camera -> skeleton space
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

bool BodyTracker::bodyBeyondThePerson() const noexcept {
  // Along the vertical, the person's points span from the soles to the head's top (or a raised
  // hand); no part of the fitted body can lie above or below them, unless the image's edge cuts
  // the person off there.
  const Vec3 up = seg_.up();
  float top = -1e9f, low = 1e9f;
  for (std::size_t i = 0; i < count_; ++i) {
    const float h = up.dot(points_[i]);
    top = std::max(top, h);
    low = std::min(low, h);
  }
  if (top < low) return false;
  float modelTop = up.dot(joint_[idx(J::Head)]) + model_.head, modelLow = 1e9f;
  for (const J j : {J::AnkleLeft, J::AnkleRight, J::FootLeft, J::FootRight})
    modelLow = std::min(modelLow, up.dot(joint_[idx(j)]) - model_.footRadius);
  const int gw = seg_.gridWidth(), gh = seg_.gridHeight();
  bool cutAbove = false, cutBelow = false;
  for (const std::int32_t c : seg_.personCells()) {
    const int row = c / gw;
    cutAbove = cutAbove || row < 2;
    cutBelow = cutBelow || row >= gh - 2;
  }
  const float margin = config_.beyondPersonM;
  return (!cutAbove && modelTop > top + margin) || (!cutBelow && modelLow < low - margin);
}

bool BodyTracker::statureOutgrown() const noexcept {
  if (statureMeasured_ || framesSinceInit_ < config_.learnFrames) return false;
  const std::optional<float> now = measureStature();
  if (!now) return false;
  if (statureMeasured_ || std::fabs(*now - model_.stature) < config_.statureGrowthM) return false;
  // The top is the head's, not a hand raised over it: both hands below the shoulders, the person
  // upright (within 20 degrees).
  const Vec3 up = seg_.up();
  const float shoulders = up.dot(joint_[idx(J::ShoulderCenter)]);
  if (up.dot(joint_[idx(J::HandLeft)]) > shoulders || up.dot(joint_[idx(J::HandRight)]) > shoulders)
    return false;
  return up_.dot(up) >= 0.94f;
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
    smoother_.reset();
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
  // recoverLimbs() assigns the points to the pose: unless it moved a limb, the first round of
  // the fit starts from that assignment.
  const bool assigned = !diag_.reinitialised && !recoverLimbs();
  for (int it = 0; it < config_.fitIterations + (diag_.reinitialised ? 2 : 0); ++it) {
    if (it > 0 || !assigned) assign();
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
  // The body drawn beyond the person's height, frame after frame: it has slid (a person who rose
  // from a chair or a bow faster than the fit followed); start afresh.
  outsideFrames_ = bodyBeyondThePerson() ? outsideFrames_ + 1 : 0;
  if (outsideFrames_ >= config_.outsideFrames) lost = true;
  // A person first seen seated or crouching was not measured (a typical adult's stature stands
  // in): seen whole and standing, they are measured.
  if (statureOutgrown()) {
    haveModel_ = false;
    lost = true;
  }
  if (lost || diag_.unexplainedFraction > config_.lostFraction) tracking_ = false;
  if (!tracking_) {
    // The pose of a lost fit is a guess: nothing is Tracked; the next frame starts afresh.
    for (std::size_t j = 0; j < kJointCount; ++j) out_.state[j] = TrackingState::Inferred;
  }
  // Over time as the SDK smooths its joints, afresh from a new pose.
  if (diag_.reinitialised) smoother_.reset();
  smoother_.apply(out_);
  // A degenerate fit (no finite direction from its points) never reaches the output: the last
  // finite skeleton is held, Inferred, and the next frame starts afresh.
  bool finite = true;
  for (const Vec3& p : out_.position) finite = finite && p.allFinite();
  for (const Vec3& p : joint_) finite = finite && p.allFinite();
  if (!finite) {
    tracking_ = false;
    out_.position = lastFinite_;
    for (std::size_t j = 0; j < kJointCount; ++j) out_.state[j] = TrackingState::Inferred;
  }
  lastFinite_ = out_.position;
  return out_;
}

}  // namespace tandem::tracking
