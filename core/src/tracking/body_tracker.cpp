// The body tracker (body_tracker.hpp): per frame, the person found, the model fitted to their
// points (model_fit.hpp), lost limbs searched for (limb_search.hpp), the person's lengths measured
// (limb_lengths.hpp), and the joints' states decided from what the sensor sees.

#include "core/tracking/body_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "body_tracker_parts.hpp"
#include "core/tracking/bent_legs.hpp"
#include "core/tracking/folded_leg.hpp"
#include "core/tracking/sdk_elbows.hpp"
#include "core/tracking/torso_volume.hpp"

namespace tandem::tracking {

using namespace detail;

namespace {

// The wrists and hands held as tracks (hand_finder.hpp) are filtered there, not again here (on
// UTD-MHAD both filters in turn placed fewer of them within 10 cm of the SDK's: doc/tuning.md).
SmoothingOptions smoothingFor(const TrackerConfig& config) {
  SmoothingOptions s = config.smoothing;
  if (config.hands.enabled && config.hands.track.enabled) s.wristsAndHands = false;
  return s;
}

// The fitted person's axes about `up` (forward: the torso's, square to up) and their lowest
// point along it, the soles (1e9 where the fit holds no point): where the legs' rules stand.
struct Footing {
  BodyAxes axes;
  float soles = 1e9f;
};
Footing footingOf(const ModelFit& fit, const Vec3& up) noexcept {
  Footing f;
  for (const Vec3& p : fit.points()) f.soles = std::min(f.soles, up.dot(p));
  const Vec3 forward = orthogonalised(fit.pose().fwd, up);
  f.axes = {up.cross(forward), up, forward};
  return f;
}

}  // namespace

BodyTracker::BodyTracker(const TrackerConfig& config)
    : config_(config), hands_(config.hands), smoother_(smoothingFor(config)) {}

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
  t.fit_.configure(in, config.maxPoints, config.outlierM);
  t.search_.configure(
      in, t.seg_, config.maxPoints,
      {config.recoverSupport, config.recoverShown, config.agreement, config.segmentation.bridgePx});
  t.lengths_.configure(in, t.seg_.stride());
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
  risingStatureM_ = 0;
  steadyStatureFrames_ = 0;
  lengths_.reset();
  search_.reset();
  partShown_.fill(1.0f);
  areaMean_ = 0;
  heldFrames_ = 0;
  fit_.reset(bodyModelForStature(1.70f));
  diag_ = {};
  out_ = Skeleton{};
  lastFinite_ = zeroJoints();
  hands_.reset();
  smoother_.reset();
}

bool BodyTracker::initialise() noexcept {
  const std::span<const Vec3> points = fit_.points();
  if (points.size() < 50) return false;
  const Vec3 up = seg_.up();
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : points) centre += p;
  centre /= static_cast<float>(points.size());
  const float top =
      highestNearAxis(points, up, centre, 0.08f, [&](const Vec3& p) { return up.dot(p); });
  if (top < -1e8f) return false;
  if (!haveModel_) {
    const std::optional<float> measured = measureStature();
    statureMeasured_ = measured.has_value();
    fit_.model() = bodyModelForStature(measured.value_or(1.70f));
    lengths_.reset();
    diag_.armScale = 1.0f;
    haveModel_ = true;
    framesSinceInit_ = 0;
  }
  diag_.statureM = fit_.model().stature;
  if (!search_.placePerson(fit_, seg_, top)) return false;
  tracking_ = true;
  ++diag_.reinitialisations;
  diag_.reinitialised = true;
  return true;
}

std::optional<float> BodyTracker::measureStature() const noexcept {
  // Stature: the head's top above the floor when the person stands on a visible floor; else,
  // when the whole person is in view (depth whose background was removed has no floor), the
  // head's top above the soles, the person's lowest point; else unknown. A person cut off at the
  // hips or thighs (a desk, a depth cut), or seated, spans under 1.3 m, less than the shortest
  // adult standing, and is not measured. The head's top: the highest point near the body's
  // vertical axis (raised hands beside the head do not count).
  const std::span<const Vec3> points = fit_.points();
  if (points.size() < 50) return std::nullopt;
  const Vec3 up = seg_.up();
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : points) centre += p;
  centre /= static_cast<float>(points.size());
  const float top =
      highestNearAxis(points, up, centre, 0.08f, [&](const Vec3& p) { return up.dot(p); });
  float low = 1e9f, topAbove = -1e9f, lowAbove = 1e9f;
  for (const Vec3& p : points) {
    low = std::min(low, up.dot(p));
    if (seg_.floorFound()) lowAbove = std::min(lowAbove, seg_.heightAboveFloor(p));
  }
  if (seg_.floorFound())
    topAbove = highestNearAxis(points, up, centre, 0.08f,
                               [&](const Vec3& p) { return seg_.heightAboveFloor(p); });
  if (top < -1e8f) return std::nullopt;
  if (seg_.floorFound() && lowAbove < 0.25f && topAbove > 1.0f)
    return std::clamp(topAbove + 0.01f, 1.0f, 2.2f);
  if (!seg_.floorFound() && wholePersonInView() && top - low > 1.3f)
    return std::clamp(top - low + 0.01f, 1.0f, 2.2f);
  return std::nullopt;
}

void BodyTracker::decideStates() noexcept {
  const BodyPose& pose = fit_.pose();
  const BodyModel& model = fit_.model();
  fit_.measureSupport();
  diag_.support = fit_.support();
  std::array<bool, kPartCount> ok{};
  for (std::size_t k = 0; k < kPartCount; ++k)
    ok[k] = diag_.support[k] >= config_.minSupport && fit_.partPoints()[k] >= 4;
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
  view_.drawBody(model, pose.joint, pose.up, pose.left, pose.fwd);
  const int reach = std::max(1, 4 / seg_.stride());
  view_.partAgreement(seg_, config_.agreement, 8, partShown_);  // 8 cells: a hand's worth
  // A limb cut by the edge of the view: the joints past where it leaves the view are not seen,
  // wherever the model puts them (the model's hand inside the view, on a forearm whose points run
  // to the image's edge, is a guess).
  const std::array<bool, kJointCount> cut = cutByTheView(reach);
  std::array<Vec3, kJointCount> reported =
      config_.joints == JointDefinition::KinectSdk
          ? sdkJoints(pose.joint, model, pose.left, pose.up, pose.fwd)
          : pose.joint;
  if (config_.joints == JointDefinition::KinectSdk) {
    placeElbowsAsTheSdk(reported);
    placeBentLegsOnTheDepth(reported);
  }
  // The wrists and hands held away from the body, on the depth (hand_finder.hpp); the elbows stay
  // where the fitted arm puts them. Not an arm cut by the view's edge: its points end there, not
  // at the fingertips.
  {
    std::array<Vec3, kJointCount> placed = pose.joint;
    hands_.place(fit_, placed, out_.timestampUs);
    const std::array<Vec3, kJointCount> placedReported =
        config_.joints == JointDefinition::KinectSdk
            ? sdkJoints(placed, model, pose.left, pose.up, pose.fwd)
            : placed;
    for (const auto [wrist, hand] :
         {std::array{J::WristLeft, J::HandLeft}, std::array{J::WristRight, J::HandRight}}) {
      if (cut[idx(wrist)] || cut[idx(hand)]) continue;
      reported[idx(wrist)] = placedReported[idx(wrist)];
      reported[idx(hand)] = placedReported[idx(hand)];
    }
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto ev = view_.evidence(pose.joint[j], model.jointDepth(j), kJointParts[j],
                                   kJointParts[j] & kLegOverlap, seg_, reach, config_.agreement);
    const bool shown = !cut[j] && ev.agree >= 2 && ev.agree >= ev.disagree + ev.covered &&
                       !insideTorsoPastMidline(pose, model, static_cast<J>(j)) &&
                       !insideHead(pose, model, static_cast<J>(j));
    out_.state[j] = supported[j] && shown ? TrackingState::Tracked : TrackingState::Inferred;
    out_.position[j] =
        Vec3(-reported[j].x(), -reported[j].y(), reported[j].z());  // camera -> skeleton space
  }
}

// A bent leg's knee and ankle as the SDK's, from the depth (bent_legs.hpp), where the person's
// lowest point is their soles: the image's bottom edge does not cut them off.
void BodyTracker::placeBentLegsOnTheDepth(std::array<Vec3, kJointCount>& reported) const noexcept {
  const int gw = seg_.gridWidth(), gh = seg_.gridHeight();
  for (const std::int32_t c : seg_.personCells())
    if (c / gw >= gh - 2) return;
  const Footing f = footingOf(fit_, seg_.up());
  if (f.soles > 1e8f) return;
  placeBentLegs(fit_.points(), fit_.parts(), f.axes, f.soles, fit_.model(), reported);
}

// A leg folded up over its hip (folded_leg.hpp): true where the person is to be placed afresh;
// while the other knee is raised towards the sensor, the folded leg is hung from its hip and the
// limbs fitted again instead.
bool BodyTracker::foldedLegLosesTheFit() noexcept {
  const Vec3 up = seg_.up();
  const std::array<bool, 2> folded = legsFoldedUp(fit_.pose().joint, up, config_.foldedLegM);
  if (!folded[0] && !folded[1]) return false;
  if (folded[0] && folded[1]) return true;
  const Footing f = footingOf(fit_, up);
  const std::size_t leg = folded[0] ? 0 : 1;
  if (!kneeRaisedStanding(fit_.pose().joint, f.axes, f.soles, fit_.model(), 1 - leg)) return true;
  hangLeg(fit_.pose(), fit_.model(), leg);
  fit_.assign();
  fit_.fitLimbs();
  return false;
}

std::array<bool, kJointCount> BodyTracker::cutByTheView(int margin) const noexcept {
  const BodyPose& pose = fit_.pose();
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
      const float d = fit_.partDistance(k, p);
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
    const bool modelLeaves = !view_.inView(pose.joint[idx(l.joints[3])], 0);
    for (std::size_t s = 0; s < l.parts.size(); ++s) {
      if (!partCut[static_cast<std::size_t>(l.parts[s])]) continue;
      for (std::size_t i = l.first[s]; i < 4; ++i) {
        const std::size_t j = idx(l.joints[i]);
        if (!(modelLeaves && view_.inView(pose.joint[j], margin))) cut[j] = true;
      }
    }
  }
  return cut;
}

bool BodyTracker::bodyBeyondThePerson() const noexcept {
  const BodyPose& pose = fit_.pose();
  const BodyModel& model = fit_.model();
  const std::span<const Vec3> points = fit_.points();
  // Along the vertical, the person's points span from the soles to the head's top (or a raised
  // hand); no part of the fitted body can lie above or below them, unless the image's edge cuts
  // the person off there.
  const Vec3 up = seg_.up();
  float top = -1e9f, low = 1e9f;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float h = up.dot(points[i]);
    top = std::max(top, h);
    low = std::min(low, h);
  }
  if (top < low) return false;
  float modelTop = up.dot(pose.joint[idx(J::Head)]) + model.head, modelLow = 1e9f;
  for (const J j : {J::AnkleLeft, J::AnkleRight, J::FootLeft, J::FootRight})
    modelLow = std::min(modelLow, up.dot(pose.joint[idx(j)]) - model.footRadius);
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

bool BodyTracker::statureOutgrown() noexcept {
  const BodyPose& pose = fit_.pose();
  if (statureMeasured_ || framesSinceInit_ < config_.learnFrames) return false;
  const std::optional<float> now = measureStature();
  // A person rising from a seat spans more frame after frame: measured at the first span over
  // 1.3 m (1.38-1.43 m halfway up UTD-MHAD's sit to stand), their legs stayed short once they
  // stood. The span is taken once it holds within statureSteadyM for statureSteadyFrames frames
  // (doc/tuning.md).
  const float previous = risingStatureM_;
  risingStatureM_ = now.value_or(0.0f);
  steadyStatureFrames_ =
      now && std::fabs(*now - previous) < config_.statureSteadyM ? steadyStatureFrames_ + 1 : 0;
  if (!now || steadyStatureFrames_ < config_.statureSteadyFrames) return false;
  if (std::fabs(*now - fit_.model().stature) < config_.statureGrowthM) return false;
  // The top is the head's, not a hand raised over it: both hands below the shoulders, the person
  // upright (within 20 degrees).
  const Vec3 up = seg_.up();
  const float shoulders = up.dot(pose.joint[idx(J::ShoulderCenter)]);
  if (up.dot(pose.joint[idx(J::HandLeft)]) > shoulders ||
      up.dot(pose.joint[idx(J::HandRight)]) > shoulders)
    return false;
  return pose.up.dot(up) >= 0.94f;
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
    hands_.restartTracks();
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
  fit_.gatherPoints(seg_);
  diag_.pointsFitted = fit_.points().size();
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
  const bool assigned =
      !diag_.reinitialised && !search_.recoverLimbs(fit_, seg_, view_, partShown_);
  for (int it = 0; it < config_.fitIterations + (diag_.reinitialised ? 2 : 0); ++it) {
    if (it > 0 || !assigned) fit_.assign();
    if (!fit_.fitTorso(seg_)) {
      lost = true;
      break;
    }
    fit_.fitHead();
    fit_.fitLimbs();
  }
  // A leg folded up over its hip does not come back by fitting (folded_leg.hpp).
  if (!lost && foldedLegLosesTheFit()) lost = true;
  fit_.assign();
  diag_.fitResidualM = fit_.residualM();
  diag_.unexplainedFraction = fit_.unexplainedFraction();
  lengths_.measureWidth(fit_, framesSinceInit_, config_.learnFrames);
  // The hands' tracks start afresh only for a new person (a new model): a fresh pose for the person
  // already tracked (the fit lost and placed again) is a guess for the arms (hanging) that its
  // placements are gated against as on any frame. Started afresh with it, the hands jumped to
  // each new pose and back (UTD-MHAD: a bending person placed afresh frame after frame; the hands'
  // frame-to-frame noise over the first second 6.04 -> 5.24 cm on subjects 1-2, 7.01 -> 5.28 cm
  // on 3-4: doc/tuning.md).
  if (diag_.reinitialised && framesSinceInit_ == 0) hands_.restartTracks();
  decideStates();
  lengths_.measureArms(fit_, framesSinceInit_, config_.learnArmFrames);
  diag_.armScale = lengths_.armScale();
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
  for (const Vec3& p : fit_.pose().joint) finite = finite && p.allFinite();
  if (!finite) {
    tracking_ = false;
    out_.position = lastFinite_;
    for (std::size_t j = 0; j < kJointCount; ++j) out_.state[j] = TrackingState::Inferred;
  }
  lastFinite_ = out_.position;
  return out_;
}

}  // namespace tandem::tracking
