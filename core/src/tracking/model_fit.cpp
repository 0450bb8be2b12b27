// The articulated body's fit to the person's points (model_fit.hpp).

#include "core/tracking/model_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "body_tracker_parts.hpp"
#include "core/tracking/segmentation.hpp"

namespace tandem::tracking {

using namespace detail;

namespace {

// The upright prior's weight against the torso points' (fitTorso). Chosen on UTD-MHAD
// (doc/tuning.md): 0.02 on subjects 3-4, 0.05 on subjects 1-2; the smaller is kept, as it gives
// up less where a person bends (sit to stand, a lunge).
constexpr float kUprightPrior = 0.02f;

}  // namespace

void ModelFit::configure(const Intrinsics& in, std::size_t maxPoints, float outlierM) {
  in_ = in;
  maxPoints_ = maxPoints;
  outlierM_ = outlierM;
  points_.assign(maxPoints, Vec3::Zero());
  part_.assign(maxPoints, -1);
  dist_.assign(maxPoints, 0.0f);
  coords_.assign(3 * maxPoints, 0.0f);
  partDist_.assign(maxPoints, 0.0f);
}

void ModelFit::reset(const BodyModel& model) noexcept {
  model_ = model;
  support_.fill(0.0f);
  residualM_ = 0;
  unexplained_ = 0;
}

void ModelFit::gatherPoints(const Segmenter& seg) noexcept {
  const auto cells = seg.personCells();
  const std::size_t k = (cells.size() + maxPoints_ - 1) / maxPoints_;
  const std::size_t step = std::max<std::size_t>(1, k);
  count_ = 0;
  float* x = coords_.data();
  float* y = x + maxPoints_;
  float* z = y + maxPoints_;
  for (std::size_t i = 0; i < cells.size() && count_ < maxPoints_; i += step) {
    const Vec3& p = seg.point(cells[i]);
    x[count_] = p.x();
    y[count_] = p.y();
    z[count_] = p.z();
    points_[count_++] = p;
  }
  pointStride_ = static_cast<float>(seg.stride()) * std::sqrt(static_cast<float>(step));
}

float ModelFit::partDistance(std::size_t part, const Vec3& p) const noexcept {
  if (part == static_cast<std::size_t>(Part::Torso))
    return torsoDistance(
        torsoShape(pose_.joint[idx(J::HipCenter)], pose_.up, pose_.left, pose_.fwd, model_), p.x(),
        p.y(), p.z());
  if (part == static_cast<std::size_t>(Part::Head)) {
    const Vec3& h = pose_.joint[idx(J::Head)];
    return sphereDistance({h.x(), h.y(), h.z(), model_.head}, p.x(), p.y(), p.z());
  }
  const PartAxis s = kPartAxis[part];
  return capsuleDistance(capsuleShape(pose_.joint[idx(s.a)], pose_.joint[idx(s.b)],
                                      model_.partRadius(static_cast<Part>(part))),
                         p.x(), p.y(), p.z());
}

void ModelFit::assign() noexcept {
  // Part by part over all points (vector loops), then the nearest part per point; the same result
  // as taking each point's parts in turn.
  partPoints_.fill(0);
  const std::size_t n = count_;
  const float* x = coords_.data();
  const float* y = x + maxPoints_;
  const float* z = y + maxPoints_;
  float* d = partDist_.data();
  float* best = dist_.data();
  std::int8_t* part = part_.data();
  std::fill_n(best, n, outlierM_);
  std::fill_n(part, n, std::int8_t{-1});
  const TorsoShape torso =
      torsoShape(pose_.joint[idx(J::HipCenter)], pose_.up, pose_.left, pose_.fwd, model_);
  keepNearest([&](float px, float py, float pz) { return torsoDistance(torso, px, py, pz); }, x, y,
              z, d, best, part, n, static_cast<std::int8_t>(Part::Torso));
  const Vec3& h = pose_.joint[idx(J::Head)];
  const SphereShape head{h.x(), h.y(), h.z(), model_.head};
  keepNearest([&](float px, float py, float pz) { return sphereDistance(head, px, py, pz); }, x, y,
              z, d, best, part, n, static_cast<std::int8_t>(Part::Head));
  for (std::size_t k = static_cast<std::size_t>(Part::Head) + 1; k < kPartCount; ++k) {
    const PartAxis s = kPartAxis[k];
    const CapsuleShape c = capsuleShape(pose_.joint[idx(s.a)], pose_.joint[idx(s.b)],
                                        model_.partRadius(static_cast<Part>(k)));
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
  residualM_ = explained ? static_cast<float>(residual / static_cast<double>(explained)) : 0.0f;
  unexplained_ = count_ ? static_cast<float>(unexplained) / static_cast<float>(count_) : 1.0f;
}

void ModelFit::placeTorsoJoints() noexcept {
  const Vec3 hc = pose_.joint[idx(J::HipCenter)];
  pose_.joint[idx(J::Spine)] = hc + pose_.up * model_.spineLower;
  const Vec3 sc = pose_.joint[idx(J::Spine)] + pose_.up * model_.spineUpper;
  pose_.joint[idx(J::ShoulderCenter)] = sc;
  pose_.joint[idx(J::ShoulderLeft)] =
      sc + pose_.left * model_.shoulderHalf - pose_.up * model_.shoulderDrop;
  pose_.joint[idx(J::ShoulderRight)] =
      sc - pose_.left * model_.shoulderHalf - pose_.up * model_.shoulderDrop;
  pose_.joint[idx(J::HipLeft)] = hc + pose_.left * model_.hipHalf - pose_.up * model_.hipDrop;
  pose_.joint[idx(J::HipRight)] = hc - pose_.left * model_.hipHalf - pose_.up * model_.hipDrop;
}

bool ModelFit::fitTorso(const Segmenter& seg) noexcept {
  // One step of robust point-to-model ICP of the rigid torso (an elliptic cylinder from the hips
  // to the shoulders): each torso point is paired with the model's surface point under it, pairs
  // weighted by a Cauchy kernel on their distance (points of a limb in front of the torso count
  // little), and the rigid motion that best maps the model points onto the data (Kabsch, weighted)
  // moves the torso.
  const Vec3 base = pose_.joint[idx(J::HipCenter)] - pose_.up * model_.hipDrop;
  const float len = model_.partLength(Part::Torso);
  const float w2 = model_.torsoHalfWidth, d2 = model_.torsoHalfDepth;
  Vec3 pc = Vec3::Zero(), cc = Vec3::Zero();
  double wsum = 0;
  std::size_t n = 0;
  auto modelPoint = [&](const Vec3& p) {
    const Vec3 q = p - base;
    const float a = std::clamp(q.dot(pose_.up), 0.0f, len);
    const float centre = model_.torsoLean * a;  // BodyModel::torsoLean
    const float l = q.dot(pose_.left), f = q.dot(pose_.fwd) - centre;
    const float rho = std::sqrt((l / w2) * (l / w2) + (f / d2) * (f / d2));
    const float k = rho > 1e-6f ? 1.0f / rho : 0.0f;
    return Vec3(base + pose_.up * a + pose_.left * (l * k) + pose_.fwd * (f * k + centre));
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
  // The upright prior: what the depth leaves open about the torso's tilt (a cylinder's visible
  // half rolls along its own curvature, arm and leg points beside it pull) drifted frame after
  // frame (a walk on UTD-MHAD: 30 degrees in half a second, the SDK's trunk upright). Two pairs a
  // half torso above and below its centre map the model's axis onto the vertical, weighted
  // kUprightPrior of the points' total weight: points that show a bend outweigh it, though a
  // trunk bent forward is still pulled a little towards upright (doc/tuning.md).
  const float half = 0.5f * len;
  h += (2.0f * kUprightPrior * static_cast<float>(wsum) * half * half) * pose_.up *
       seg.up().transpose();
  Eigen::JacobiSVD<Mat3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 rot = svd.matrixV() * svd.matrixU().transpose();
  if (rot.determinant() < 0) {
    Mat3 v = svd.matrixV();
    v.col(2) *= -1.0f;
    rot = v * svd.matrixU().transpose();
  }
  if (!rot.allFinite()) rot = Mat3::Identity();
  const Vec3 t = pc - rot * cc;
  Vec3 hc = rot * pose_.joint[idx(J::HipCenter)] + t;
  Vec3 up = (rot * pose_.up).normalized();
  Vec3 left = orthogonalised(rot * pose_.left, up);
  // A person stands upright within 60 degrees; facing the sensor within 90 degrees, forward
  // (left x up) points at the camera.
  if (up.dot(seg.up()) < 0.5f) up = pose_.up;
  left = orthogonalised(left, up);
  if (left.cross(up).dot(-hc) < 0 && std::fabs(left.cross(up).dot(hc.normalized())) > 0.5f)
    left = -left;
  // The torso's turn (yaw) is weakly seen from the front of the torso alone: a turned ellipse's
  // visible arc is fitted almost as well by a less turned one shifted sideways. The two thighs,
  // when both hang down, give the pelvis's left-right line directly: the line between their axes
  // at the hips' height.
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
  const Vec3 dirL = (pose_.joint[idx(J::KneeLeft)] - pose_.joint[idx(J::HipLeft)]).normalized();
  const Vec3 dirR = (pose_.joint[idx(J::KneeRight)] - pose_.joint[idx(J::HipRight)]).normalized();
  // Only when both thighs are well seen (a thigh half hidden behind the other biases its centre).
  const bool bothSeen = support_[static_cast<std::size_t>(Part::ThighL)] > 0.5f &&
                        support_[static_cast<std::size_t>(Part::ThighR)] > 0.5f;
  // Each thigh's points' centre lies on its axis; the axis at the hips is that centre taken back
  // along the thigh's direction to its hip's level. The centres themselves, taken as they were,
  // brought a rising thigh's side of the pelvis forward by half the thigh's rise: at each knee
  // lift of the virtual marching the torso turned with the thigh, 45 degrees, a shoulder 18 cm off
  // (doc/tuning.md).
  auto atHip = [&](const Vec3& centre, const Vec3& hip, const Vec3& dir) {
    return Vec3(centre - (centre - hip).dot(dir) * dir);
  };
  if (bothSeen && wl > 8 && wr > 8 && dirL.dot(-up) > 0.85f && dirR.dot(-up) > 0.85f) {
    const Vec3 lr = orthogonalised(atHip(thighL / wl, pose_.joint[idx(J::HipLeft)], dirL) -
                                       atHip(thighR / wr, pose_.joint[idx(J::HipRight)], dirR),
                                   up);
    if (lr.dot(left) > 0.7f) left = orthogonalised(0.5f * left + 0.5f * lr, up);
  }
  pose_.up = up;
  pose_.left = left;
  pose_.fwd = pose_.left.cross(pose_.up);
  const Vec3 mean = hc;
  // Height along the spine from the top of the head: the highest person points within 8 cm of
  // the spine's line (across the view). The torso points' centre alone drifts (a torso placed low
  // takes in thigh points and sinks further); the crown does not.
  const Vec3 side = pose_.up.cross(mean).normalized();
  const float axis = side.dot(mean);
  const float top = highestNearAxis(points(), pose_.up, mean, 0.08f,
                                    [&](const Vec3& p) { return pose_.up.dot(p); });
  std::size_t near = 0;
  for (std::size_t i = 0; i < count_; ++i)
    if (std::fabs(side.dot(points_[i]) - axis) <= 0.08f && pose_.up.dot(points_[i]) > top - 0.05f)
      ++near;
  const float expectTop = pose_.up.dot(hc) + (model_.stature - model_.hipCentreHeight);
  if (near >= 3 && std::fabs(top - expectTop) < 0.25f) hc += pose_.up * (top - expectTop);
  pose_.joint[idx(J::HipCenter)] = hc;
  placeTorsoJoints();
  return true;
}

void ModelFit::fitHead() noexcept {
  // The head's centre: its points' mean moved back along their view rays by the visible
  // hemisphere's mean depth (kSphereFrontMean), not a cylinder's.
  const float shift = kSphereFrontMean * model_.head;
  Vec3 mean = Vec3::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < count_; ++i) {
    if (part_[i] != static_cast<std::int8_t>(Part::Head)) continue;
    mean += points_[i] + points_[i].normalized() * shift;
    ++n;
  }
  const Vec3 sc = pose_.joint[idx(J::ShoulderCenter)];
  Vec3 dir = pose_.up;
  if (n >= 8) {
    const Vec3 d = (mean / static_cast<float>(n) - sc).normalized();
    if (d.dot(pose_.up) > 0.7f) dir = d;
  }
  pose_.joint[idx(J::Head)] = sc + dir * model_.neck;
}

// The scatter and sum of a part's points seen from `from`, each point moved `shift` along its view
// ray (onto the part's axis, behind the visible surface) and weighted by a Cauchy kernel of its
// distance to the model; returns how many points the part has.
std::size_t ModelFit::weightedScatter(Part part, const Vec3& from, float shift, Mat3& scatter,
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

void ModelFit::fitChain(Part upper, Part lower, std::size_t root, std::size_t mid, std::size_t end,
                        std::size_t tip, bool arm) noexcept {
  const Mat3 r = pose_.frame();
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
    Vec3 dir = r * pose_.localDir[child];
    const bool limited = parent.squaredNorm() > 0.5f;
    auto folds = [&](const Vec3& d) { return limited && d.dot(parent) < minCos; };
    if (n >= 6) {
      Vec3 d;
      if (directionFrom(from, scatter, sum, d)) {
        if (!folds(d)) dir = d;  // else the last direction holds
      }
    }
    if (folds(dir)) dir = (dir - parent * (dir.dot(parent) - minCos)).normalized();
    pose_.localDir[child] = r.transpose() * dir;
    return Vec3(from + dir * length);
  };
  // The thigh's limit is the fold against the torso's down direction, taken as its parent.
  const Vec3 m =
      fitSegment(upper, pose_.joint[root], mid, model_.partLength(upper),
                 arm ? Vec3(Vec3::Zero()) : Vec3(-pose_.up), arm ? kMaxFoldCos : kMinThighDown);
  pose_.joint[mid] = m;
  const float l2 = arm ? model_.forearm : model_.shin;
  const Vec3 e = fitSegment(lower, m, end, l2, (m - pose_.joint[root]).normalized(), kMaxFoldCos);
  pose_.joint[end] = e;
  const Vec3 d2 = (e - m) / l2;
  if (arm) {
    pose_.joint[tip] = e + d2 * model_.hand;
  } else {
    // The foot points forwards and a little down from the ankle (15 degrees).
    const Vec3 f = (pose_.fwd * 0.966f - pose_.up * 0.259f).normalized();
    pose_.joint[tip] = e + f * model_.foot;
  }
}

void ModelFit::fitFoot(Part part, std::size_t knee, std::size_t ankle, std::size_t tip) noexcept {
  // The foot from the ankle: the principal direction of its points seen from the ankle joint (the
  // feet's cells near the floor are kept by the segmentation, segmentation.hpp), held within the
  // ankle's range of motion against the shin (Kapandji, "The Physiology of the Joints": flexion
  // 20-30 degrees, extension 30-50 degrees from the foot square to the shin); with too few points
  // the last direction (in the torso's frame) holds.
  const Mat3 r = pose_.frame();
  const Vec3 a = pose_.joint[ankle];
  const Vec3 shin = (a - pose_.joint[knee]).normalized();
  // Standing, the forefoot joint lies 15 degrees under the ankle's horizontal (ankle 0.039 H,
  // forefoot joint about half of it, 0.09 H ahead): 75 degrees from the shin's downward line.
  const Vec3 ahead = orthogonalised(pose_.fwd, shin);
  const Vec3 neutral = (ahead * 0.966f + shin * 0.259f).normalized();
  constexpr float kMostFlexed = -0.259f;   // cos 105 degrees: 30 degrees of flexion
  constexpr float kMostExtended = 0.906f;  // cos 25 degrees: 50 degrees of extension
  // The foot points ahead of the shin, never behind it (the heel's side): within that range and
  // turned outwards at most 45 degrees, its share ahead is at least sin 25 cos 45 = 0.3.
  constexpr float kLeastAhead = 0.25f;
  auto within = [&](const Vec3& d) {
    const float c = d.dot(shin);
    return c >= kMostFlexed && c <= kMostExtended && d.dot(ahead) >= kLeastAhead;
  };
  Vec3 dir = r * pose_.localDir[tip];
  if (!(dir.squaredNorm() > 0.5f) || !within(dir)) dir = neutral;
  const float shift = kFrontHalfMean * model_.footRadius;
  Mat3 scatter;
  Vec3 sum;
  const std::size_t n = weightedScatter(part, a, shift, scatter, sum);
  Vec3 d;
  if (n >= 6 && directionFrom(a, scatter, sum, d) && within(d)) dir = d;
  pose_.localDir[tip] = r.transpose() * dir;
  pose_.joint[tip] = a + dir * model_.foot;
}

void ModelFit::fitLimbs() noexcept {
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

void ModelFit::measureSupport() noexcept {
  // Support of a part: its points against the points its visible area would give at its depth.
  for (std::size_t k = 0; k < kPartCount; ++k) {
    const auto part = static_cast<Part>(k);
    const PartAxis s = kPartAxis[k];
    const Vec3 c = 0.5f * (pose_.joint[idx(s.a)] + pose_.joint[idx(s.b)]);
    const float z = std::max(0.3f, c.z());
    const float footprint = (z * pointStride_ / in_.fx) * (z * pointStride_ / in_.fy);
    float area;
    if (part == Part::Torso)
      area = 2.0f * model_.torsoHalfWidth * model_.partLength(part);
    else if (part == Part::Head)
      area = 3.14159f * model_.head * model_.head;
    else
      area = 2.0f * model_.partRadius(part) * model_.partLength(part);
    const float expected = area / footprint;
    support_[k] = static_cast<float>(partPoints_[k]) / expected;
  }
}

}  // namespace tandem::tracking
