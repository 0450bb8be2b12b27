#include "core/repetitions.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace tandem {
namespace {

// The limbs a pose is made of: every feature but the HipRight one, which repeats the pelvis
// direction (features.hpp).
constexpr bool counted(std::size_t joint) {
  return joint != kRootJoint && joint != index(Joint::HipRight);
}

float distance2(const JointDirections& a, const JointDirections& b) noexcept {
  float d = 0;
  for (std::size_t i = 0; i < kJointCount; ++i)
    if (counted(i)) d += (a[i] - b[i]).squaredNorm();
  return d;
}

struct Excursion {
  std::size_t first = 0, last = 0;
  JointDirections away = zeroJoints();  // the mean displacement from the start pose, far part
  float awayNorm = 0;
};

// Excursions of the distance from the start pose, each with its mean displacement over its
// frames beyond kExpertPeakShare (a plateau of several poses at about the same distance, as a
// horse stance's steps and its hold, gives the same mean in every repetition, where its single
// farthest frame may fall on any of them).
std::vector<Excursion> excursions(std::span<const JointDirections> f, const JointDirections& start) {
  std::vector<float> d(f.size());
  float largest = 0;
  for (std::size_t t = 0; t < f.size(); ++t) {
    d[t] = std::sqrt(distance2(f[t], start));
    largest = std::max(largest, d[t]);
  }
  std::vector<Excursion> out;
  if (largest <= 0) return out;
  bool inside = false;
  Excursion e;
  std::size_t lastLow = 0, far = 0;
  auto close = [&](std::size_t last) {
    e.last = last;
    for (std::size_t i = 1; i < kJointCount; ++i) e.away[i] /= float(far);
    e.awayNorm = std::sqrt(distance2(e.away, zeroJoints()));
    out.push_back(e);
    inside = false;
  };
  for (std::size_t t = 0; t < f.size(); ++t) {
    if (!inside && d[t] > kExpertPeakShare * largest) {
      inside = true;
      e = {};
      e.first = lastLow;
      far = 0;
    }
    if (inside) {
      if (d[t] > kExpertPeakShare * largest) {
        for (std::size_t i = 1; i < kJointCount; ++i)
          if (counted(i)) e.away[i] += f[t][i] - start[i];
        ++far;
      }
      if (d[t] < kExpertReturnShare * largest) close(t);
    }
    if (!inside && d[t] < kExpertReturnShare * largest) lastLow = t;
  }
  if (inside) close(f.size() - 1);  // the recording ends on the way back
  return out;
}

// The shortest run of excursions that repeats (their far poses alike), or all of them.
std::size_t period(const std::vector<Excursion>& ex) {
  const std::size_t n = ex.size();
  for (std::size_t p = 1; p < n; ++p) {
    if (n % p != 0) continue;
    bool repeats = true;
    for (std::size_t i = 0; i + p < n && repeats; ++i) {
      const float apart = std::sqrt(distance2(ex[i].away, ex[i + p].away));
      repeats = apart <= kSamePeakShare * std::min(ex[i].awayNorm, ex[i + p].awayNorm);
    }
    if (repeats) return p;
  }
  return n;
}

}  // namespace

JointDirections startPose(std::span<const JointDirections> features) noexcept {
  JointDirections start = zeroJoints();
  for (std::size_t t = 0; t < std::min(features.size(), kRepStartPoseFrames); ++t)
    for (std::size_t i = 1; i < kJointCount; ++i) start[i] += features[t][i];
  for (std::size_t i = 1; i < kJointCount; ++i) {
    const float n = start[i].norm();
    start[i] = n > 0 ? Vec3(start[i] / n) : Vec3::Zero();
  }
  return start;
}

std::vector<JointDirections> poseFeatures(std::span<const Skeleton> frames) {
  std::vector<JointDirections> out(frames.size(), zeroJoints());
  JointWeights w{};
  for (std::size_t t = 0; t < frames.size(); ++t)
    productFeatures(frames[t], out[t], w, t > 0 ? &out[t - 1] : nullptr);
  return out;
}

Result<BodyFrame> startBodyFrame(std::span<const Skeleton> frames) {
  if (frames.empty()) return fail(ErrorCode::BadInput, "no frames");
  return bodyFrameFrom(
      trackedMedianSkeleton(frames.first(std::min(frames.size(), kRepStartPoseFrames))));
}

Result<RepetitionModel> findRepetitions(std::span<const Skeleton> expert) {
  if (expert.size() < 2 * kRepStartPoseFrames)
    return fail(ErrorCode::BadInput, "the expert's recording is too short for repetitions");
  const std::vector<JointDirections> f = poseFeatures(expert);
  const JointDirections start = startPose(f);
  const std::vector<Excursion> ex = excursions(f, start);
  if (ex.empty()) return fail(ErrorCode::Refused, "the expert does not move: no repetition");
  float largest = 0;
  for (const JointDirections& pose : f) largest = std::max(largest, distance2(pose, start));
  const std::size_t p = period(ex);
  if (p > kMaxRepetitionPhases)
    return fail(ErrorCode::Refused, "the expert's movement has more than " +
                                        std::to_string(kMaxRepetitionPhases) +
                                        " parts that do not repeat");
  RepetitionModel m;
  m.phases = p;
  m.returnDistance = kExpertReturnShare * std::sqrt(largest);
  const std::size_t reps = ex.size() / p;
  for (std::size_t k = 0; k < p; ++k) {
    JointDirections axis = zeroJoints();
    for (std::size_t r = 0; r < reps; ++r)
      for (std::size_t i = 0; i < kJointCount; ++i) axis[i] += ex[r * p + k].away[i] / float(reps);
    // Scaled so that the expert's farthest frame along it is 1 (the mean over its repetitions).
    float peak = 0;
    for (std::size_t r = 0; r < reps; ++r) {
      const Excursion& e = ex[r * p + k];
      float most = 0;
      for (std::size_t t = e.first; t <= e.last; ++t) {
        float dot = 0;
        for (std::size_t i = 0; i < kJointCount; ++i)
          if (counted(i)) dot += (f[t][i] - start[i]).dot(axis[i]);
        most = std::max(most, dot);
      }
      peak += most / float(reps);
    }
    m.axis[k] = axis;
    m.axisPeak[k] = peak;
  }
  // The expert's repetitions and their ranges, measured as a user's are.
  RepetitionCounter counter;
  counter.configure(m, reps + 1);
  for (const Skeleton& s : expert) counter.push(s);
  if (counter.count() == 0)
    return fail(ErrorCode::Refused, "the expert's repetitions could not be told apart");
  m.expert.assign(counter.repetitions().begin(), counter.repetitions().end());
  m.target = counter.meanRange();
  float widest = -1;
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    m.worked[a] = m.target[a] >= kWorkedRangeDeg;
    if (m.worked[a] && m.target[a] > widest) {
      widest = m.target[a];
      m.mainAngle = a;
    }
  }
  return m;
}

namespace {

Result<std::vector<Skeleton>> inStartBodyFrame(std::span<const Skeleton> frames) {
  auto frame = startBodyFrame(frames);
  if (!frame) return std::unexpected(frame.error());
  std::vector<Skeleton> body(frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) toBodyFrame(frames[k], *frame, body[k]);
  return body;
}

}  // namespace

Result<RepetitionModel> expertRepetitions(std::span<const Skeleton> expert) {
  auto body = inStartBodyFrame(expert);
  if (!body) return std::unexpected(body.error());
  return findRepetitions(*body);
}

Result<RecordingRepetitions> countRepetitions(const RepetitionModel& model,
                                              std::span<const Skeleton> user) {
  auto body = inStartBodyFrame(user);
  if (!body) return std::unexpected(body.error());
  RepetitionCounter counter;
  counter.configure(model, user.size() / 2 + 1);
  for (const Skeleton& s : *body) counter.push(s);
  RecordingRepetitions out;
  out.count = counter.count();
  out.repetitions.assign(counter.repetitions().begin(), counter.repetitions().end());
  out.meanRange = counter.meanRange();
  return out;
}

void RepetitionCounter::configure(const RepetitionModel& model, std::size_t maxRecorded) {
  model_ = &model;
  recorded_.clear();
  recorded_.reserve(maxRecorded);
  reset();
}

void RepetitionCounter::reset() noexcept {
  recorded_.clear();
  start_ = last_ = zeroJoints();
  frame_ = count_ = phasesDone_ = nextPhase_ = repFirst_ = 0;
  away_ = false;
  peak_.fill(0);
  progress_ = 0;
  smoother_.reset();
  extent_.reset();
  rangeSum_.fill(0);
}

void RepetitionCounter::push(const Skeleton& s) noexcept {
  if (!model_ || model_->phases == 0) return;
  JointDirections f;
  productFeatures(s, f, weights_, frame_ > 0 ? &last_ : nullptr);
  last_ = f;
  const MotionAngles smoothed = smoother_.push(motionAngles(s));
  extent_.add(smoothed);
  const std::size_t t = frame_++;
  if (t < kRepStartPoseFrames) {
    for (std::size_t i = 1; i < kJointCount; ++i) start_[i] += f[i];
    if (t + 1 == kRepStartPoseFrames) {
      for (std::size_t i = 1; i < kJointCount; ++i) {
        const float n = start_[i].norm();
        start_[i] = n > 0 ? Vec3(start_[i] / n) : Vec3::Zero();
      }
    }
    return;
  }
  float best = 0;
  for (std::size_t k = 0; k < model_->phases; ++k) {
    float dot = 0;
    for (std::size_t i = 0; i < kJointCount; ++i)
      if (counted(i)) dot += (f[i] - start_[i]).dot(model_->axis[k][i]);
    const float p = model_->axisPeak[k] > 0 ? dot / model_->axisPeak[k] : 0.0f;
    peak_[k] = std::max(peak_[k], p);
    best = std::max(best, p);
  }
  progress_ = best;
  if (!away_) {
    if (best >= kCountedProgress) away_ = true;
    if (!away_) peak_.fill(0);  // an excursion's peaks are those since it left
    return;
  }
  if (std::sqrt(distance2(f, start_)) >= model_->returnDistance) return;
  away_ = false;
  const auto phase = static_cast<std::size_t>(
      std::distance(peak_.begin(), std::max_element(peak_.begin(), peak_.begin() + model_->phases)));
  peak_.fill(0);
  if (excursionDone(phase)) {  // the next repetition starts from here
    extent_.reset();
    extent_.add(smoothed);
  }
}

bool RepetitionCounter::excursionDone(std::size_t phase) noexcept {
  const std::size_t p = model_->phases;
  if (phasesDone_ == 0 || phase != nextPhase_) phasesDone_ = 0;  // (re)start with this one
  ++phasesDone_;
  nextPhase_ = (phase + 1) % p;
  if (phasesDone_ < p) return false;
  phasesDone_ = 0;
  ++count_;
  const MotionAngles r = extent_.ranges();
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) rangeSum_[a] += r[a];
  if (recorded_.size() < recorded_.capacity()) recorded_.push_back({repFirst_, frame_ - 1, r});
  repFirst_ = frame_;
  return true;
}

MotionAngles RepetitionCounter::meanRange() const noexcept {
  MotionAngles m{};
  for (std::size_t a = 0; a < kMotionAngleCount; ++a)
    m[a] = count_ > 0 ? rangeSum_[a] / float(count_) : 0.0f;
  return m;
}

}  // namespace tandem
