// The search for the person's limbs (limb_search.hpp).

#include "core/tracking/limb_search.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include <Eigen/Eigenvalues>

#include "body_tracker_parts.hpp"
#include "core/tracking/model_fit.hpp"
#include "core/tracking/segmentation.hpp"

namespace tandem::tracking {

using namespace detail;

namespace {

constexpr float kFoldedBackCos = -0.819f;  // cos 145 degrees
// A hand found in front of the torso this far from the model's hand: the arm is searched for.
constexpr float kReachMovedM = 0.15f;
// An elbow placed on the forearm's line in front of the torso (armAlongRay) this far from the
// model's: the arm is searched for.
constexpr float kElbowMovedM = 0.08f;
// ... or its wrist this far from the model's, the elbow where the model has it (a forearm swung
// forward from an elbow in place, the model's hanging): the arm is searched for.
constexpr float kWristMovedM = 0.15f;
// A new placement of a limb is taken where the whole body drawn with it agrees with the depth by
// more than this many grid cells better than drawn with the current one: a few cells either way
// are the silhouette's noise, and on a body fitted badly (both counts far below zero) a placement
// a hair better is no evidence (UTD-MHAD subject 4's squat: a right elbow moved across the body
// for 3 cells, after which the torso stayed 10 cm in front of the person). Chosen on UTD-MHAD
// subjects 1-2: 1-3 cells alike, 5 the most joints within 10 cm of the SDK's, 8 and 10 fewer
// (doc/tuning.md).
constexpr int kClearlyBetterCells = 5;
// The shins' split is the person's left-right line only where it runs across the view ray by more
// than this cosine (cos 37 degrees): chosen on UTD-MHAD subjects 1-2, 0.7 and 0.8 alike
// (doc/tuning.md). A person turned 40 degrees from the sensor (the virtual people) splits at 0.64.
constexpr float kMostSplitAlongRay = 0.8f;

// The resting arm in the torso's frame (left, up, forward): straight down, 10 degrees away from
// the body.
Vec3 restingArm(bool left) {
  const float c10 = 0.985f, s10 = 0.174f;
  return {left ? s10 : -s10, -c10, 0.0f};
}

}  // namespace

void LimbSearch::configure(const Intrinsics& in, const Segmenter& seg, std::size_t maxPoints,
                           const RecoveryOptions& options) {
  in_ = in;
  options_ = options;
  near_.assign(maxPoints, 0);
  nearOther_.assign(maxPoints, 0.0f);
  const auto cells =
      static_cast<std::size_t>(seg.gridWidth()) * static_cast<std::size_t>(seg.gridHeight());
  geo_.assign(cells, 0.0f);
  heap_.assign(cells, HeapEntry{});
  heapPos_.assign(cells, -1);
  edge_.assign(4 * cells, 0.0f);
  hop_.assign(4 * cells, 1);
  piece_.assign(cells, -1);
  pieceSize_.assign(cells, 0);
  stack_.assign(cells, 0);
}

void LimbSearch::reset() noexcept {
  recoverTick_ = 0;
  extremaCount_ = 0;
}

bool LimbSearch::placePerson(ModelFit& fit, const Segmenter& seg, float top) noexcept {
  BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();
  const std::span<const Vec3> points = fit.points();
  const std::span<const std::int8_t> parts = fit.parts();
  const Vec3 up = seg.up();
  // Torso: the points between 0.55 and 0.8 of the stature below the head top give its centre.
  const float hc = top - (model.stature - model.hipCentreHeight);
  Vec3 mean = Vec3::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float h = up.dot(points[i]);
    if (h > top - 0.45f * model.stature && h < top - 0.2f * model.stature) {
      mean += points[i] + points[i].normalized() * kFrontHalfMean * model.torsoHalfDepth;
      ++n;
    }
  }
  if (n < kMinTorsoPoints) return false;
  mean /= static_cast<float>(n);
  pose.up = up;
  pose.left = orthogonalised(Vec3(1, 0, 0), pose.up);
  // The turn from the two shins (standing, they are apart): the points between 0.12 and 0.28 of
  // the stature above the feet, split across their main horizontal direction; the line between
  // the two halves' axes is the person's left-right line.
  {
    const float feet = top - model.stature;
    Vec3 c = Vec3::Zero();
    std::size_t m = 0;
    Mat3 cov = Mat3::Zero();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const float h = up.dot(points[i]) - feet;
      if (h < 0.12f * model.stature || h > 0.28f * model.stature) continue;
      c += points[i];
      ++m;
    }
    if (m >= 20) {
      c /= static_cast<float>(m);
      const Mat3 flat = Mat3::Identity() - up * up.transpose();
      for (std::size_t i = 0; i < points.size(); ++i) {
        const float h = up.dot(points[i]) - feet;
        if (h < 0.12f * model.stature || h > 0.28f * model.stature) continue;
        const Vec3 d = flat * (points[i] - c);
        cov += d * d.transpose();
      }
      Eigen::SelfAdjointEigenSolver<Mat3> eig(cov);
      const Vec3 e = eig.eigenvectors().col(2);
      Vec3 a = Vec3::Zero(), b = Vec3::Zero();
      std::size_t na = 0, nb = 0;
      const float shift = kFrontHalfMean * model.shinRadius;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const float h = up.dot(points[i]) - feet;
        if (h < 0.12f * model.stature || h > 0.28f * model.stature) continue;
        const Vec3 q = points[i] + points[i].normalized() * shift;
        if ((points[i] - c).dot(e) > 0) {
          a += q;
          ++na;
        } else {
          b += q;
          ++nb;
        }
      }
      // Not where the split runs along the view ray (within 37 degrees): that is no two shins side
      // by side but a seated person's feet pointing at the sensor, near and far (the stature below
      // a seated person's head reaches under the floor, and the band takes the feet), and the
      // person came out turned 50-60 degrees one way or the other at each fresh placement
      // (UTD-MHAD sit to stand, the torso's first-second noise; doc/tuning.md). Facing the sensor
      // is kept then.
      const Vec3 ray = orthogonalised(c, up);
      if (na >= 8 && nb >= 8 && std::fabs(e.dot(ray)) < kMostSplitAlongRay) {
        Vec3 lr = a / static_cast<float>(na) - b / static_cast<float>(nb);
        lr -= up * up.dot(lr);
        if (lr.norm() > 0.08f) {
          lr.normalize();
          if (lr.cross(up).dot(-c) < 0) lr = -lr;  // facing the sensor
          pose.left = lr;
        }
      }
    }
  }
  pose.fwd = pose.left.cross(pose.up);
  pose.joint[idx(J::HipCenter)] = mean + pose.up * (hc - pose.up.dot(mean));
  fit.placeTorsoJoints();
  const Mat3 r = pose.frame();
  // The standing pose: arms down, a little away from the body; legs straight down.
  pose.localDir.fill(Vec3(0, -1, 0));
  pose.localDir[idx(J::ElbowLeft)] = pose.localDir[idx(J::WristLeft)] = restingArm(true);
  pose.localDir[idx(J::ElbowRight)] = pose.localDir[idx(J::WristRight)] = restingArm(false);
  auto hang = [&](std::size_t root, std::size_t mid, std::size_t end, std::size_t tip, float l1,
                  float l2, float l3, bool arm) {
    pose.joint[mid] = pose.joint[root] + r * pose.localDir[mid] * l1;
    pose.joint[end] = pose.joint[mid] + r * pose.localDir[end] * l2;
    pose.joint[tip] =
        arm ? Vec3(pose.joint[end] + r * pose.localDir[end] * l3)
            : Vec3(pose.joint[end] + (pose.fwd * 0.966f - pose.up * 0.259f).normalized() * l3);
  };
  hang(idx(J::ShoulderLeft), idx(J::ElbowLeft), idx(J::WristLeft), idx(J::HandLeft), model.upperArm,
       model.forearm, model.hand, true);
  hang(idx(J::ShoulderRight), idx(J::ElbowRight), idx(J::WristRight), idx(J::HandRight),
       model.upperArm, model.forearm, model.hand, true);
  hang(idx(J::HipLeft), idx(J::KneeLeft), idx(J::AnkleLeft), idx(J::FootLeft), model.thigh,
       model.shin, model.foot, false);
  hang(idx(J::HipRight), idx(J::KneeRight), idx(J::AnkleRight), idx(J::FootRight), model.thigh,
       model.shin, model.foot, false);
  pose.joint[idx(J::Head)] = pose.joint[idx(J::ShoulderCenter)] + pose.up * model.neck;
  // Limbs towards the geodesic extrema (raised or stretched limbs).
  geodesicExtrema(fit, seg);
  pointLimbsAtExtrema(fit);
  // Enough torso points under the placed pose to fit it from.
  fit.assign();
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i)
    k += parts[i] == static_cast<std::int8_t>(Part::Torso);
  return k >= kMinTorsoPoints;
}

void LimbSearch::pointLimbsAtExtrema(ModelFit& fit) noexcept {
  BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();

  const Mat3 r = pose.frame();
  const Vec3 hc = pose.joint[idx(J::HipCenter)];
  const float shoulderH = model.spineLower + model.spineUpper;
  for (std::size_t e = 0; e < extremaCount_; ++e) {
    const Vec3 local = r.transpose() * (extrema_[e] - hc);
    const float lateral = local.x(), height = local.y();
    // The head: above the shoulders, near the spine's line.
    if (height > shoulderH && std::fabs(lateral) < model.shoulderHalf) continue;
    const bool leftSide = lateral > 0;
    // Hands reach no lower than about 0.3 H under HipCenter standing; feet lie far below it.
    if (height > -0.3f * model.stature) {
      const std::size_t sh = leftSide ? idx(J::ShoulderLeft) : idx(J::ShoulderRight);
      const Vec3 d = extrema_[e] - pose.joint[sh];
      if (d.norm() < 0.1f || d.norm() > model.upperArm + model.forearm + model.hand + 0.1f)
        continue;
      const Vec3 dl = r.transpose() * d.normalized();
      const std::size_t el = sh + 1;
      pose.localDir[el] = pose.localDir[el + 1] = dl;
      pose.joint[el] = pose.joint[sh] + r * dl * model.upperArm;
      pose.joint[el + 1] = pose.joint[el] + r * dl * model.forearm;
      pose.joint[el + 2] = pose.joint[el + 1] + r * dl * model.hand;
    } else {
      const std::size_t hip = leftSide ? idx(J::HipLeft) : idx(J::HipRight);
      const Vec3 d = extrema_[e] - pose.joint[hip];
      if (d.norm() < 0.2f || d.norm() > model.thigh + model.shin + 0.15f) continue;
      const Vec3 dl = r.transpose() * d.normalized();
      const std::size_t kn = hip + 1;
      pose.localDir[kn] = pose.localDir[kn + 1] = dl;
      pose.joint[kn] = pose.joint[hip] + r * dl * model.thigh;
      pose.joint[kn + 1] = pose.joint[kn] + r * dl * model.shin;
      pose.joint[kn + 2] =
          pose.joint[kn + 1] + (pose.fwd * 0.966f - pose.up * 0.259f).normalized() * model.foot;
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

bool LimbSearch::recoverLimbs(ModelFit& fit, const Segmenter& seg, ModelDepth& view,
                              const std::array<float, kPartCount>& partShown) noexcept {
  const BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();
  const std::span<const Vec3> points = fit.points();
  const std::span<const std::int8_t> parts = fit.parts();

  // A limb that lost its points (a fast arm, a leg fitted into the other) does not come back by
  // local fitting: its far end is searched for afresh among the geodesic extrema of the body's
  // surface (Plagemann et al.), as on re-initialisation, but limb by limb, and a new placement is
  // taken only where it explains clearly more of the depth than the current one.
  // Weak: too few of its points, or its drawn surface mostly contradicted by the depth in the
  // last frame (fitted into free space or onto another surface; visibility.hpp).
  // A forearm folded back onto its upper arm (the elbow bent past 145 degrees, near the fit's
  // limit of 150) explains the upper arm's own points, so its support stays high where the real
  // forearm hangs elsewhere: an arm dropped from held out to the side leaves the model's forearm
  // folded up to the shoulder.
  auto foldedBack = [&](const Chain& c) {
    if (!c.arm) return false;
    const Vec3 upperDir = (pose.joint[idx(c.mid)] - pose.joint[idx(c.root)]).normalized();
    const Vec3 lowerDir = (pose.joint[idx(c.end)] - pose.joint[idx(c.mid)]).normalized();
    return upperDir.dot(lowerDir) < kFoldedBackCos;
  };
  auto lost = [&](const Chain& c) {
    const auto u = static_cast<std::size_t>(c.upper), l = static_cast<std::size_t>(c.lower);
    return fit.support()[u] < options_.support || fit.support()[l] < options_.support ||
           partShown[u] < options_.shown || partShown[l] < options_.shown || foldedBack(c);
  };
  // An arm whose depth the model leaves unexplained (an arm stretched towards the sensor, in
  // front of the torso: more than outlierM from every part as the model stands) is searched for
  // too, with the farthest of those points from its shoulder, on its side of the body, as one
  // more extremum.
  fit.assign();
  std::array<Vec3, 2> farthest = {Vec3::Zero(), Vec3::Zero()};
  std::array<std::size_t, 2> unexplained{};
  std::array<float, 2> far2{};
  for (std::size_t a = 0; a < 2; ++a) {
    const Chain& c = kChains[a];
    const Vec3 s = pose.joint[idx(c.root)];
    const float reach = model.upperArm + model.forearm + 2.0f * model.hand;
    const Vec3 outward = a == 0 ? pose.left : Vec3(-pose.left);
    const Vec3 centre = pose.joint[idx(J::ShoulderCenter)];
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (parts[i] >= 0 || (points[i] - centre).dot(outward) < 0) continue;
      const float d2 = (points[i] - s).squaredNorm();
      if (d2 > reach * reach) continue;
      ++unexplained[a];
      if (d2 > far2[a]) {
        far2[a] = d2;
        farthest[a] = points[i];
      }
    }
  }
  // A hand's worth of points at the arm's distance (the grid's points per square metre there).
  const float z = std::max(0.5f, pose.joint[idx(J::ShoulderCenter)].z());
  const float perSquareM = in_.fx * in_.fy / (z * z) / (fit.pointStride() * fit.pointStride());
  const auto handPoints =
      static_cast<std::size_t>(std::max(8.0f, 0.5f * perSquareM * model.hand * model.hand));
  // An arm reaching towards the sensor whose model hand lies elsewhere is searched for every
  // frame: it moves fast (a punch, a push) and nothing else brings it back.
  bool reaching = false;
  for (std::size_t a = 0; a < 2; ++a) {
    reaching_[a] = forwardReach(fit, a, handPoints, reachHand_[a]) &&
                   (reachHand_[a] - pose.joint[idx(kChains[a].tip)]).norm() > kReachMovedM;
    reaching = reaching || reaching_[a];
  }
  // An arm whose forearm lies along a line in front of the torso, its elbow placed elsewhere than
  // on that line: tried every frame, as the arm swings there and back within a repetition. Its
  // elbow on the line but its wrist elsewhere: tried as any weak limb, every other frame (every
  // frame, UTD-MHAD subjects 1-2 lost basketball 88.2 -> 87.2 %, boxing 87.8 -> 87.3 %).
  bool alongRay = false;
  for (std::size_t a = 0; a < 2; ++a) {
    alongRayCount_[a] = armAlongRay(fit, a, handPoints, alongRay_[a]);
    bool elbowElsewhere = false, wristElsewhere = false;
    for (std::size_t k = 0; k < alongRayCount_[a]; ++k) {
      const ArmPlacement& p = alongRay_[a][k];
      elbowElsewhere =
          elbowElsewhere || (p.elbow - pose.joint[idx(kChains[a].mid)]).norm() > kElbowMovedM;
      wristElsewhere =
          wristElsewhere || (p.wrist - pose.joint[idx(kChains[a].end)]).norm() > kWristMovedM;
    }
    if (!elbowElsewhere && !wristElsewhere) alongRayCount_[a] = 0;
    alongRay = alongRay || elbowElsewhere;
  }
  std::array<bool, 4> search{};
  bool weak = false;
  for (std::size_t k = 0; k < kChains.size(); ++k) {
    search[k] = lost(kChains[k]) ||
                (k < 2 && (unexplained[k] >= handPoints || reaching_[k] || alongRayCount_[k] > 0));
    weak = weak || search[k];
  }
  // Searching costs a few geodesic passes: a limb that stays weak (hidden behind the body) is
  // searched for every other frame, not every frame.
  if (!weak || ((recoverTick_++ & 1u) != 0 && !reaching && !alongRay)) return false;
  geodesicExtrema(fit, seg);
  for (std::size_t a = 0; a < 2; ++a)
    if (unexplained[a] >= handPoints && extremaCount_ < extrema_.size())
      extrema_[extremaCount_++] = farthest[a];
  bool moved = false;
  for (std::size_t k = 0; k < kChains.size(); ++k)
    if (search[k]) moved = recoverChain(fit, seg, view, k) || moved;
  return moved;
}

bool LimbSearch::recoverChain(ModelFit& fit, const Segmenter& seg, ModelDepth& view,
                              std::size_t chain) noexcept {
  BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();
  const std::span<const Vec3> points = fit.points();
  const std::span<const std::int8_t> parts = fit.parts();
  const std::span<const float> dist = fit.distances();

  const Chain& c = kChains[chain];
  const std::size_t root = idx(c.root), mid = idx(c.mid), end = idx(c.end), tip = idx(c.tip);
  const float l1 = model.partLength(c.upper);
  const float l2 = c.arm ? model.forearm : model.shin;
  const float r1 = model.partRadius(c.upper), r2 = model.partRadius(c.lower);
  const Vec3 s = pose.joint[root];
  // Far end beyond the last joint on the surface: the fingertips (a whole hand, 2x the wrist to
  // palm-centre length) or the sole under the ankle.
  const float beyond = c.arm ? 2.0f * model.hand : 0.6f * model.foot;
  const float reach = l1 + l2 + beyond + 0.05f;
  // The points within reach and their distance to the rest of the body (the other parts).
  const auto upper = static_cast<std::int8_t>(c.upper), lower = static_cast<std::int8_t>(c.lower);
  nearCount_ = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if ((points[i] - s).squaredNorm() > reach * reach) continue;
    float other = 1e9f;
    if (parts[i] >= 0 && parts[i] != upper && parts[i] != lower) {
      other = dist[i];
    } else {
      for (std::size_t k = 0; k < kPartCount; ++k) {
        if (k == static_cast<std::size_t>(c.upper) || k == static_cast<std::size_t>(c.lower))
          continue;
        other = std::min(other, fit.partDistance(k, points[i]));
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
      const Vec3& p = points[static_cast<std::size_t>(near_[q])];
      const float d = std::min(capsuleDistance(upperCapsule, p.x(), p.y(), p.z()),
                               capsuleDistance(lowerCapsule, p.x(), p.y(), p.z()));
      n += d < kNear;
    }
    return static_cast<float>(n);
  };
  const Vec3 footDir = (pose.fwd * 0.966f - pose.up * 0.259f).normalized();
  auto tipOf = [&](const Vec3& m, const Vec3& e) {
    return c.arm ? Vec3(e + (e - m).normalized() * model.hand) : Vec3(e + footDir * model.foot);
  };
  const float current = score(pose.joint[mid], pose.joint[end], pose.joint[tip]);
  float best = current + std::max(8.0f, 0.25f * std::fabs(current));  // clearly better
  bool found = false;
  Vec3 bestM = Vec3::Zero(), bestE = Vec3::Zero();
  const Mat3 r = pose.frame();
  // The arm's hand in front of the torso, when found, is tried after the extrema; its best
  // placement is kept apart (reachScore: the points it explains).
  const bool reaching = c.arm && reaching_[chain];
  float reachScore = -1;
  Vec3 reachM = Vec3::Zero(), reachE = Vec3::Zero();
  for (std::size_t x = 0; x < extremaCount_ + (reaching ? 1 : 0); ++x) {
    const bool target = x == extremaCount_;
    const Vec3& surface = target ? reachHand_[chain] : extrema_[x];
    // The surface point lies a limb's radius in front of the axis, along the view ray.
    const Vec3 ext = surface + surface.normalized() * r2;
    const Vec3 d = ext - s;
    const float dn = d.norm();
    if (dn > reach || dn < 0.1f) continue;
    // Of the other limbs' extrema: skip ones that lie on another part already (hands on hips).
    float other = 1e9f;
    for (std::size_t k = 0; k < kPartCount; ++k) {
      if (k == static_cast<std::size_t>(c.upper) || k == static_cast<std::size_t>(c.lower))
        continue;
      other = std::min(other, fit.partDistance(k, surface));
    }
    if (other < kNear && !target) continue;
    // The last joint (wrist, ankle) a far end's length back towards the root.
    const Vec3 u = d / dn;
    const float de = std::clamp(dn - beyond, 0.05f, l1 + l2 - 1e-3f);
    const Vec3 e = s + u * de;
    // The middle joint on the circle of points l1 from the root and l2 from the end (two-bone
    // inverse kinematics); the bend's direction is tried every 45 degrees and scored on the depth.
    const float a = (l1 * l1 - l2 * l2 + de * de) / (2.0f * de);
    const float h = std::sqrt(std::max(0.0f, l1 * l1 - a * a));
    const Vec3 b1 = orthogonalised(c.arm ? Vec3(-pose.up) : Vec3(pose.fwd), u);
    const Vec3 b2 = u.cross(b1);
    for (int k = 0; k < 8; ++k) {
      const float ang = static_cast<float>(k) * 0.7853982f;
      const Vec3 m = s + u * a + (b1 * std::cos(ang) + b2 * std::sin(ang)) * h;
      if (!c.arm) {
        // A knee bends backwards only: the shin's direction against the thigh's forward side;
        // the thigh rises no higher than the hip's flexion allows.
        const Vec3 thigh = (m - s).normalized(), shin = (e - m).normalized();
        if (shin.dot(orthogonalised(pose.fwd, thigh)) > 0.26f ||
            thigh.dot(-pose.up) < kMinThighDown)
          continue;
      }
      const float sc = score(m, e, tipOf(m, e));
      if (target) {
        if (sc > reachScore) {
          reachScore = sc;
          reachM = m;
          reachE = e;
        }
        continue;
      }
      if (sc > best) {
        best = sc;
        bestM = m;
        bestE = e;
        found = true;
      }
    }
  }
  // An arm put down after a push, a throw or a punch often leaves no extremum (the hanging hand
  // touches the thigh: a short path on the surface), and many of its points lie within kNear of
  // the torso and thigh drawn beside them, so it cannot score clearly better: the resting arm, as
  // placed on a new person, is one more placement where it explains no fewer points than the
  // current one, judged by the depth.
  // The reaching arm is taken where it explains more of the arm's points than the current one:
  // those in front of the torso lie beyond every other part, so the whole body's agreement is not
  // asked (the torso drawn behind a foreshortened arm covers the same cells either way).
  if (reaching && reachScore > current) {
    pose.joint[mid] = reachM;
    pose.joint[end] = reachE;
    pose.joint[tip] = tipOf(reachM, reachE);
    pose.localDir[mid] = r.transpose() * (reachM - s).normalized();
    pose.localDir[end] = r.transpose() * (reachE - reachM).normalized();
    return true;
  }
  const Vec3 down = r * restingArm(chain == 0);
  const Vec3 restM = s + down * l1, restE = restM + down * l2;
  const bool rest = c.arm && score(restM, restE, tipOf(restM, restE)) >= current;
  const std::size_t along = c.arm ? alongRayCount_[chain] : 0;
  if (!found && !rest && along == 0) return false;
  // The points near the new limb may be another part's surface that its own model does not quite
  // reach (an arm laid across the chest takes the chest's points): a new placement is taken only
  // when the whole body drawn with it agrees better with the measured depth, over the image region
  // of all the placements tried, than drawn with the current one (a real limb elsewhere left
  // unexplained counts against it), and clearly so (kClearlyBetterCells).
  const std::array<Vec3, 3> was = {pose.joint[mid], pose.joint[end], pose.joint[tip]};
  std::array<std::array<Vec3, 3>, 4> tried{};
  std::size_t count = 0;
  if (found) tried[count++] = {bestM, bestE, tipOf(bestM, bestE)};
  if (rest) tried[count++] = {restM, restE, tipOf(restM, restE)};
  for (std::size_t k = 0; k < along; ++k) {
    const ArmPlacement& p = alongRay_[chain][k];
    tried[count++] = {p.elbow, p.wrist, tipOf(p.elbow, p.wrist)};
  }
  GridBox region = gridBox(seg, s, was, std::max(r1, r2));
  for (std::size_t k = 0; k < count; ++k)
    region.extend(gridBox(seg, s, tried[k], std::max(r1, r2)));
  // What a placement must exceed: the current one's agreement by the margin, then the best so far.
  int toBeat = depthAgreement(fit, seg, view, region) + kClearlyBetterCells;
  std::size_t taken = count;
  for (std::size_t k = 0; k < count; ++k) {
    pose.joint[mid] = tried[k][0];
    pose.joint[end] = tried[k][1];
    pose.joint[tip] = tried[k][2];
    const int a = depthAgreement(fit, seg, view, region);
    if (a > toBeat) {
      toBeat = a;
      taken = k;
    }
  }
  const std::array<Vec3, 3>& now = taken < count ? tried[taken] : was;
  pose.joint[mid] = now[0];
  pose.joint[end] = now[1];
  pose.joint[tip] = now[2];
  if (taken == count) return false;
  pose.localDir[mid] = r.transpose() * (now[0] - s).normalized();
  pose.localDir[end] = r.transpose() * (now[1] - now[0]).normalized();
  return true;
}

GridBox LimbSearch::gridBox(const Segmenter& seg, const Vec3& root,
                            const std::array<Vec3, 3>& joints, float radius) const noexcept {
  GridBox box;
  const Intrinsics& in = in_;
  const float s = static_cast<float>(seg.stride());
  auto add = [&](const Vec3& p) {
    if (!(p.z() > 0.1f)) return;
    const float u = (in.fx * p.x() / p.z() + in.cx) / s, v = (in.fy * p.y() / p.z() + in.cy) / s;
    const float ru = radius * in.fx / (p.z() * s), rv = radius * in.fy / (p.z() * s);
    if (!(std::isfinite(u) && std::isfinite(v) && std::isfinite(ru) && std::isfinite(rv))) return;
    // Clamped as floats (one cell beyond the grid either side) before becoming ints: a far-off
    // projection does not fit an int.
    auto cell = [](float c, int size) {
      return static_cast<int>(std::clamp(c, -1.0f, static_cast<float>(size)));
    };
    box.x0 = std::min(box.x0, cell(std::floor(u - ru), seg.gridWidth()));
    box.y0 = std::min(box.y0, cell(std::floor(v - rv), seg.gridHeight()));
    box.x1 = std::max(box.x1, cell(std::ceil(u + ru), seg.gridWidth()));
    box.y1 = std::max(box.y1, cell(std::ceil(v + rv), seg.gridHeight()));
  };
  add(root);
  for (const Vec3& p : joints) add(p);
  box.x0 = std::max(box.x0, 0);
  box.y0 = std::max(box.y0, 0);
  box.x1 = std::min(box.x1, seg.gridWidth() - 1);
  box.y1 = std::min(box.y1, seg.gridHeight() - 1);
  return box;
}

int LimbSearch::depthAgreement(const ModelFit& fit, const Segmenter& seg, ModelDepth& view,
                               const GridBox& box) const noexcept {
  const BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();

  // The body drawn as the sensor would see it (visibility.hpp: the same parts drawBody() draws,
  // here only those whose image reaches the box); per grid cell of the box: +1 where the
  // front-most model surface lies within the depth margin of a person point, -1 where it lies
  // off it or over no person (free space), -1 for a person point that no part covers.
  view.clear();
  auto overlaps = [&](const GridBox& b) {
    return b.x0 <= box.x1 && box.x0 <= b.x1 && b.y0 <= box.y1 && box.y0 <= b.y1;
  };
  const Vec3 base = pose.joint[idx(J::HipCenter)] - pose.up * model.hipDrop;
  const Vec3 top = base + pose.up * model.partLength(Part::Torso);
  const float torsoR = std::max(model.torsoHalfWidth, model.torsoHalfDepth);
  if (overlaps(gridBox(seg, base, {top, top, top}, torsoR)))
    view.addEllipticCylinder(static_cast<std::int8_t>(Part::Torso), base, pose.up,
                             model.partLength(Part::Torso), pose.left, model.torsoHalfWidth,
                             pose.fwd, model.torsoHalfDepth);
  const Vec3& head = pose.joint[idx(J::Head)];
  if (overlaps(gridBox(seg, head, {head, head, head}, model.head)))
    view.addCapsule(static_cast<std::int8_t>(Part::Head), head, head, model.head);
  for (std::size_t k = static_cast<std::size_t>(Part::Head) + 1; k < kPartCount; ++k) {
    const auto p = static_cast<Part>(k);
    const Vec3& a = pose.joint[idx(kPartAxis[k].a)];
    const Vec3& b = pose.joint[idx(kPartAxis[k].b)];
    if (overlaps(gridBox(seg, a, {b, b, b}, model.partRadius(p))))
      view.addCapsule(static_cast<std::int8_t>(k), a, b, model.partRadius(p));
  }
  int score = 0;
  const int w = seg.gridWidth();
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const auto c = static_cast<std::int32_t>(y * w + x);
      const bool person = seg.isPerson(c) && seg.point(c).z() > 0;
      const auto cell = static_cast<std::size_t>(c);
      if (view.frontPart(cell) == ModelDepth::kNone) {
        score -= person ? 1 : 0;
        continue;
      }
      const float z = seg.point(c).z();
      score += person && std::fabs(z - view.frontDepth(cell)) <= options_.agreement.at(z) ? 1 : -1;
    }
  }
  return score;
}

}  // namespace tandem::tracking
