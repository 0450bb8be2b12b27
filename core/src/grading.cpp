#include "core/grading.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/base/statistics.hpp"

namespace tandem {
namespace {

constexpr std::size_t kHipL = index(Joint::HipLeft), kHipR = index(Joint::HipRight);
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The median over the seen frames of one feature's chord from its start pose, the confidence-
// weighted mean direction of the first kStartPoseFrames (kAxisSwayWeight); 0 where it is never
// seen. direction(k) and weight(k) give frame k's; scratch: at least `frames` floats, reordered
// (fixed storage: the frame loop's finish() grades further takes through this without allocating).
template <class Direction, class Weight>
float medianChordFromStart(std::size_t frames, Direction direction, Weight weight,
                           std::span<float> scratch) noexcept {
  Vec3 start = Vec3::Zero();
  for (std::size_t k = 0; k < std::min(frames, kStartPoseFrames); ++k)
    start += weight(k) * direction(k);
  const float n = start.norm();
  if (!(n > 0)) return 0.0f;
  start /= n;
  std::size_t seen = 0;
  for (std::size_t k = 0; k < frames; ++k)
    if (weight(k) > 0) scratch[seen++] = (direction(k) - start).norm();
  return median(scratch.first(seen));
}

}  // namespace

Result<void> Grader::configure(std::size_t capacityFrames, std::size_t window, GradingMethod method,
                               std::size_t userCapacityFrames) {
  method_ = method;
  // Exponential forgetting per 30 Hz frame with the live time constant.
  forget_ = std::exp(-1.0f / (30.0f * kLiveTimeConstantS));
  tolerance_.assign(capacityFrames, JointCosts{});
  holdLength_.assign(capacityFrames, {});
  moving_.assign(capacityFrames, JointCosts{});
  const std::size_t kept = userCapacityFrames ? userCapacityFrames : 2 * capacityFrames;
  for (std::size_t k = 0; k < kAxisFeatures.size(); ++k) {
    userAxis_[k].assign(kept, Vec3::Zero());
    userAxisWeight_[k].assign(kept, 0.0f);
  }
  swayScratch_.assign(std::max(kept, capacityFrames), 0.0f);
  return bank_.configure(capacityFrames, window,
                         method == GradingMethod::Product ? WarpPath::Shared : WarpPath::PerJoint,
                         userCapacityFrames);
}

Result<void> Grader::setRoutine(std::span<const JointDirections> expert, const Sensitivity& nu,
                                std::span<const JointWeights> expertWeights,
                                const FeatureNoise& expertNoise) {
  nu_ = nu;
  expertNoise_ = expertNoise;
  if (method_ != GradingMethod::Product) {
    auto r = bank_.setExpert(expert);
    reset();
    return r;
  }
  // The range-of-motion tolerance: per expert frame and feature, a share of how far the expert's
  // limb has turned from its start pose (the weighted mean of the routine's first frames; SPEC
  // §9: a routine starts in its start pose). Fixed storage from configure(): no allocation.
  const std::size_t m = std::min(expert.size(), tolerance_.size());
  const bool weighted = expertWeights.size() == expert.size();
  JointDirections start = zeroJoints();
  for (std::size_t b = 0; b < std::min(m, kStartPoseFrames); ++b) {
    for (std::size_t i = 1; i < kJointCount; ++i)
      start[i] += (weighted ? expertWeights[b][i] : 1.0f) * expert[b][i];
  }
  for (std::size_t i = 1; i < kJointCount; ++i) {
    const float n = start[i].norm();
    start[i] = n > 0 ? Vec3(start[i] / n) : Vec3::Zero();
  }
  for (std::size_t b = 0; b < m; ++b) {
    tolerance_[b][0] = 0.0f;
    for (std::size_t i = 1; i < kJointCount; ++i)
      tolerance_[b][i] =
          start[i].isZero() ? 0.0f : kRangeTolerance * (expert[b][i] - start[i]).norm();
  }
  findMovement(expert.first(m), weighted ? expertWeights.first(m) : expertWeights, start,
               expertNoise);
  findHolds(expert.first(m), weighted ? expertWeights.first(m) : expertWeights, expertNoise);
  expertSway_ = JointCosts{};
  for (std::size_t i : kAxisFeatures) {
    expertSway_[i] = medianChordFromStart(
        m, [&](std::size_t b) { return expert[b][i]; },
        [&](std::size_t b) { return weighted ? expertWeights[b][i] : 1.0f; },
        std::span(swayScratch_).first(m));
  }
  auto r = bank_.setExpert(expert, expertWeights,
                           expert.size() <= tolerance_.size()
                               ? std::span<const JointCosts>(tolerance_.data(), expert.size())
                               : std::span<const JointCosts>{});
  setUserNoise(userNoise_);
  reset();
  return r;
}

void Grader::findMovement(std::span<const JointDirections> expert,
                          std::span<const JointWeights> weights, const JointDirections& start,
                          const FeatureNoise& noise) noexcept {
  const bool weighted = weights.size() == expert.size();
  for (std::size_t i = 1; i < kJointCount; ++i) {
    // Away beyond noise: two readings of one direction differ by sqrt(2) sigma RMS.
    const float away = kMovingSigmas * std::sqrt(2.0f) * noise.sigma[i];
    float range = 0.0f;
    for (std::size_t b = 0; b < expert.size(); ++b) {
      const bool seen = (!weighted || weights[b][i] > 0) && !start[i].isZero();
      const float chord = seen ? (expert[b][i] - start[i]).norm() : 0.0f;
      range = std::max(range, chord);
      moving_[b][i] = chord > away ? 1.0f : 0.0f;
    }
    // A limb the exercise keeps still is graded over the whole path.
    if (range < kMovedLimbChord)
      for (std::size_t b = 0; b < expert.size(); ++b) moving_[b][i] = 0.0f;
  }
}

bool Grader::movedByTheExercise(std::size_t joint) const noexcept {
  for (std::size_t b = 0; b < bank_.expertFrames() && b < moving_.size(); ++b)
    if (moving_[b][joint] > 0) return true;
  return false;
}

void Grader::findHolds(std::span<const JointDirections> expert,
                       std::span<const JointWeights> weights, const FeatureNoise& noise) noexcept {
  const FeatureNoise typical = typicalFeatureNoise();
  const bool weighted = weights.size() == expert.size();
  const std::size_t m = expert.size();
  for (std::size_t i = 1; i < kJointCount; ++i) {
    // Two noisy readings of one direction differ by sqrt(2) sigma RMS (feature_noise.hpp).
    const float limit =
        kDeadZoneSigmas * std::sqrt(2.0f) * std::min(noise.sigma[i], typical.sigma[i]);
    for (std::size_t b = 0; b < m; ++b) {
      std::size_t held = 0, misses = 0;
      for (std::size_t k = b + 1; k < m && k - b <= kLongestHoldFrames; ++k) {
        const bool seen = !weighted || (weights[b][i] > 0 && weights[k][i] > 0);
        if (!seen || (expert[k][i] - expert[b][i]).norm() <= limit) {
          held = k - b;
          misses = 0;
        } else if (++misses > kHoldOutlierFrames) {
          break;
        }
      }
      holdLength_[b][i] = static_cast<std::uint16_t>(held);
    }
  }
}

JointCosts Grader::liveLocalCosts() const noexcept {
  const std::size_t best = bank_.bestExpertFrame();
  JointCosts c = bank_.localCosts(best);
  const std::size_t m = bank_.expertFrames();
  if (best >= m || best >= holdLength_.size()) return c;
  for (std::size_t i = 1; i < kJointCount; ++i) {
    if (holdLength_[best][i] < kLiveLookaheadFrames) continue;
    const std::size_t from = best + holdLength_[best][i] + 1;
    const std::size_t to = std::min(m, from + kLiveLookaheadFrames);
    for (std::size_t b = from; b < to; ++b) c[i] = std::min(c[i], bank_.localJointCost(b, i));
  }
  return c;
}

void Grader::setUserNoise(const FeatureNoise& user) noexcept {
  userNoise_ = user;
  if (method_ == GradingMethod::Product) bank_.setDeadZone(deadZone(userNoise_, expertNoise_));
}

void Grader::reset() noexcept {
  bank_.reset();
  features_ = zeroJoints();
  weights_.fill(0.0f);
  costs_ = JointCosts{};
  scores_.fill(1.0f);
  liveSum_.fill(0.0f);
  liveWeight_.fill(0.0f);
  liveD_.fill(0.0f);
  live_.fill(kNaN);
  userAxisFrames_ = 0;
  reportedTracked_.fill(0.0f);
}

void Grader::push(const Skeleton& userInBodyFrame) noexcept {
  const JointDirections previous = features_;
  const bool first = bank_.userFrames() == 0;
  if (method_ == GradingMethod::Paper) {
    jointDirections(userInBodyFrame, features_, &previous);
    bank_.push(features_);
    costs_ = bank_.costs();
    tandem::limbScores(costs_, nu_, scores_);
    live_ = scores_;
    liveD_ = costs_;
    return;
  }
  productFeatures(userInBodyFrame, features_, weights_, first ? nullptr : &previous,
                  &userNoise_.length);
  bank_.push(features_, &weights_);
  for (std::size_t i = 1; i < kJointCount; ++i) {
    const auto [from, to] = featureEnds(i);
    const bool tracked = userInBodyFrame.state[from] == TrackingState::Tracked &&
                         userInBodyFrame.state[to] == TrackingState::Tracked;
    reportedTracked_[i] += tracked ? 1.0f : 0.0f;
  }
  if (userAxisFrames_ < userAxis_[0].size()) {
    for (std::size_t k = 0; k < kAxisFeatures.size(); ++k) {
      userAxis_[k][userAxisFrames_] = features_[kAxisFeatures[k]];
      userAxisWeight_[k][userAxisFrames_] = weights_[kAxisFeatures[k]];
    }
    ++userAxisFrames_;
  }
  costs_ = bank_.costs();
  costs_[kHipR] = costs_[kHipL];  // the pelvis, graded once, shown on both hip limbs
  tandem::limbScores(costs_, nu_, scores_);

  // Live: the local cost at the current best match, with exponential forgetting, normalised by
  // the equally forgotten confidence (so a start or a stretch of guesses is not biased to 0).
  const JointCosts c = liveLocalCosts();
  for (std::size_t i = 1; i < kJointCount; ++i) {
    liveSum_[i] = forget_ * liveSum_[i] + c[i];
    liveWeight_[i] = forget_ * liveWeight_[i] + weights_[i];
    liveD_[i] = liveWeight_[i] > 0 ? liveSum_[i] / liveWeight_[i] : 0.0f;
  }
  liveD_[kHipR] = liveD_[kHipL];
  tandem::limbScores(liveD_, nu_, live_);
  for (std::size_t limb = 0; limb < kLimbCount; ++limb) {
    const std::size_t i = limbChild(limb) == kHipR ? kHipL : limbChild(limb);
    if (!(liveWeight_[i] > 0)) live_[limb] = kNaN;  // not graded yet: grey
  }
}

float Grader::costSum(const JointCosts& d) const noexcept {
  const float sum = tandem::sessionCost(d);
  return method_ == GradingMethod::Product ? sum - d[kHipR] : sum;
}

float Grader::sessionCost() const noexcept {
  return costSum(costs_);
}

JointCosts Grader::closedJointCosts(JointCosts* ranking) const noexcept {
  if (method_ == GradingMethod::Paper) {
    if (ranking) *ranking = costs_;
    return costs_;
  }
  JointCosts d = bank_.closedCosts();
  JointCosts overMovement{}, share{};
  IdtwBank::BareCosts bare;
  const bool replayed = bank_.closedMovementCosts(moving_, overMovement, share, &bare);
  JointCosts r = replayed ? bare.whole : d;
  if (replayed) {
    for (std::size_t i = 1; i < kJointCount; ++i) {
      if (share[i] < kMinMovingShare) continue;
      d[i] = std::max(d[i], overMovement[i]);
      r[i] = std::max(r[i], bare.overMovement[i]);
    }
  }
  const float frames = static_cast<float>(bank_.userFrames());
  for (std::size_t i = 1; i < kJointCount; ++i) {
    if (movedByTheExercise(i)) continue;
    r[i] *= i >= index(Joint::HipLeft) ? kStillLegRankWeight : kStillLimbRankWeight;
    r[i] *= frames > 0 ? reportedTracked_[i] / frames : 0.0f;  // its tracked frames only (grading.hpp)
  }
  const JointCosts sway = axisSwayCosts();
  for (std::size_t i = 1; i < kJointCount; ++i) r[i] += sway[i];
  d[kHipR] = d[kHipL];
  r[kHipR] = r[kHipL];
  if (ranking) *ranking = r;
  return d;
}

JointCosts Grader::axisSwayCosts() const noexcept {
  JointCosts out{};
  const std::size_t n = userAxisFrames_;
  if (n == 0) return out;
  for (std::size_t k = 0; k < kAxisFeatures.size(); ++k) {
    const std::size_t i = kAxisFeatures[k];
    if (movedByTheExercise(i)) continue;
    const float sway = medianChordFromStart(
        n, [&](std::size_t a) { return userAxis_[k][a]; },
        [&](std::size_t a) { return userAxisWeight_[k][a]; }, swayScratch_);
    out[i] = kAxisSwayWeight * std::max(0.0f, sway - expertSway_[i]);
  }
  return out;
}

LimbScores Grader::limbScoresOf(const JointCosts& d) const noexcept {
  LimbScores z{};
  tandem::limbScores(d, nu_, z);
  return z;
}

Result<RoutineFeatures> routineFeatures(std::span<const Skeleton> frames, GradingMethod method,
                                        std::optional<Vec3> up) {
  auto frame = method == GradingMethod::Paper ? bodyFrameOfRecording(frames)
                                              : robustBodyFrameOfRecording(frames, up);
  if (!frame) return std::unexpected(frame.error());
  RoutineFeatures out;
  out.frame = *frame;
  out.features.resize(frames.size());
  out.weights.resize(frames.size());
  std::vector<Skeleton> body(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) toBodyFrame(frames[k], *frame, body[k]);
  if (method == GradingMethod::Product) {
    const FrameRange still = stillestFrames(frames);
    out.noise = measureFeatureNoise(std::span(body).subspan(still.begin, still.count));
  } else {
    out.noise = typicalFeatureNoise();
  }
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const JointDirections* previous = k > 0 ? &out.features[k - 1] : nullptr;
    if (method == GradingMethod::Paper) {
      jointDirections(body[k], out.features[k], previous);
      out.weights[k].fill(1.0f);
    } else {
      productFeatures(body[k], out.features[k], out.weights[k], previous, &out.noise.length);
    }
  }
  return out;
}

Result<std::vector<JointDirections>> recordingFeatures(std::span<const Skeleton> frames,
                                                       GradingMethod method) {
  auto r = routineFeatures(frames, method);
  if (!r) return std::unexpected(r.error());
  return std::move(r->features);
}

Result<GradeResult> gradeRecording(std::span<const Skeleton> expert, std::span<const Skeleton> user,
                                   const GradingOptions& options) {
  auto ex = routineFeatures(expert, options.method, options.expertUp);
  if (!ex) return fail(ex.error().code, "expert: " + ex.error().message);
  auto us = routineFeatures(user, options.method, options.userUp);
  if (!us) return fail(us.error().code, "user: " + us.error().message);

  Grader grader;
  if (auto r = grader.configure(ex->features.size(), options.window, options.method, user.size());
      !r) {
    return std::unexpected(r.error());
  }
  if (auto r = grader.setRoutine(ex->features, options.nu, ex->weights, ex->noise); !r) {
    return std::unexpected(r.error());
  }
  grader.setUserNoise(us->noise);
  GradeResult out;
  if (options.traceLive) out.live.reserve(user.size());
  Skeleton body;
  for (const Skeleton& s : user) {
    toBodyFrame(s, us->frame, body);
    grader.push(body);
    if (options.traceLive) out.live.push_back(grader.liveScores());
  }
  out.frames = user.size();
  JointCosts ranking{};
  out.jointCosts = grader.closedJointCosts(&ranking);
  out.limbScores = grader.limbScoresOf(out.jointCosts);
  out.sessionCost = grader.sessionCostOf(ranking);
  out.rankingCosts = ranking;
  out.rankingCosts[kHipR] = options.method == GradingMethod::Product ? 0.0f : ranking[kHipR];
  out.openSessionCost = grader.sessionCost();
  out.liveScores = grader.liveScores();
  return out;
}

bool TakeCombiner::add(float sessionCost, const JointCosts& rankingCosts) noexcept {
  costSum_ += sessionCost;
  for (std::size_t i = 0; i < kJointCount; ++i) rankingSum_[i] += rankingCosts[i];
  const bool nearer = takes_ == 0 || sessionCost < nearestCost_;  // ties: the first
  if (nearer) {
    nearest_ = takes_;
    nearestCost_ = sessionCost;
  }
  ++takes_;
  return nearer;
}

float TakeCombiner::sessionCost() const noexcept {
  return takes_ ? costSum_ / static_cast<float>(takes_) : 0.0f;
}

JointCosts TakeCombiner::rankingCosts() const noexcept {
  JointCosts mean{};
  if (takes_ == 0) return mean;
  for (std::size_t i = 0; i < kJointCount; ++i)
    mean[i] = rankingSum_[i] / static_cast<float>(takes_);
  return mean;
}

Result<GradeResult> gradeAgainstTakes(std::span<const std::vector<Skeleton>> takes,
                                      std::span<const Skeleton> user,
                                      const GradingOptions& options) {
  if (takes.empty()) return fail(ErrorCode::InvalidArgument, "no take of the expert to grade against");
  std::optional<GradeResult> nearest;
  TakeCombiner combined;
  for (std::size_t k = 0; k < takes.size(); ++k) {
    auto r = gradeRecording(takes[k], user, options);
    if (!r) {
      return takes.size() == 1 ? std::move(r)
                               : fail(r.error().code, "take " + std::to_string(k + 1) + ": " +
                                                          r.error().message);
    }
    if (combined.add(r->sessionCost, r->rankingCosts)) nearest = std::move(*r);
  }
  nearest->take = combined.nearest();
  nearest->sessionCost = combined.sessionCost();
  nearest->rankingCosts = combined.rankingCosts();
  return std::move(*nearest);
}

}  // namespace tandem
