#include "core/repetitions.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/base/statistics.hpp"
#include <limits>

namespace tandem {
namespace {

// The limbs a pose is made of: every feature but the HipRight one, which repeats the pelvis
// direction (features.hpp), and the hands and feet: 8 cm limbs whose jitter turns them by tens of
// degrees, and whose movement the forearm and shin carry.
constexpr bool counted(std::size_t joint) {
  return joint != kRootJoint && joint != index(Joint::HipRight) &&
         joint != index(Joint::HandLeft) && joint != index(Joint::HandRight) &&
         joint != index(Joint::FootLeft) && joint != index(Joint::FootRight);
}

// The same displacement of the other side of the body: left and right limbs exchanged, the body
// frame's x (across) reversed. The pelvis feature (HipLeft to HipRight) also turns end for end.
JointDirections mirrored(const JointDirections& d) noexcept {
  constexpr std::array<std::size_t, kJointCount> kOther = {0,  1,  2,  3,  8,  9,  10, 11, 4,  5,
                                                           6,  7,  16, 17, 18, 19, 12, 13, 14, 15};
  JointDirections out = zeroJoints();
  for (std::size_t i = 1; i < kJointCount; ++i) {
    const Vec3& v = d[kOther[i]];
    out[i] = Vec3(-v.x(), v.y(), v.z());
  }
  out[index(Joint::HipLeft)] = Vec3(d[index(Joint::HipLeft)].x(), -d[index(Joint::HipLeft)].y(),
                                    -d[index(Joint::HipLeft)].z());
  out[index(Joint::HipRight)] = Vec3::Zero();
  return out;
}

float distance2(const JointDirections& a, const JointDirections& b) noexcept {
  float d = 0;
  for (std::size_t i = 0; i < kJointCount; ++i)
    if (counted(i)) d += (a[i] - b[i]).squaredNorm();
  return d;
}

// The distance over the limbs the expert works, each weighted by its share of the expert's
// movement (RepetitionModel::limbWeight): a person who sways, or rests a little differently
// between repetitions, moves limbs that the exercise does not.
float workedDistance(const JointDirections& a, const JointDirections& b,
                     const JointWeights& w) noexcept {
  float d = 0;
  for (std::size_t i = 0; i < kJointCount; ++i)
    if (counted(i)) d += w[i] * (a[i] - b[i]).squaredNorm();
  return std::sqrt(d);
}

struct Excursion {
  std::size_t first = 0, last = 0;
  JointDirections away = zeroJoints();  // the mean displacement from the start pose, far part
  float awayNorm = 0;
  std::vector<std::size_t> far;  // the far part's frames
};

// Excursions of the distance from the start pose, each with its mean displacement over its
// frames beyond kExpertPeakShare (a plateau of several poses at about the same distance, as a
// horse stance's steps and its hold, gives the same mean in every repetition, where its single
// farthest frame may fall on any of them). Read as the counter reads a user: from after the
// start pose's frames (the tracker's first frame from depth can be far from any pose, and made
// an excursion of its own and the recording's largest distance).
std::vector<Excursion> excursions(std::span<const JointDirections> f, const JointDirections& start,
                                  float& largest) {
  std::vector<float> raw(f.size()), d(f.size());
  largest = 0;
  for (std::size_t t = kRepStartPoseFrames; t < f.size(); ++t) {
    raw[t] = std::sqrt(distance2(f[t], start));
    // The running median, as the counter reads it.
    std::array<float, kSignalMedianFrames> v{};
    const std::size_t n = std::min(t + 1 - kRepStartPoseFrames, kSignalMedianFrames);
    for (std::size_t i = 0; i < n; ++i) v[i] = raw[t - i];
    d[t] = median(std::span(v).first(n));
    largest = std::max(largest, d[t]);
  }
  std::vector<Excursion> out;
  if (largest <= 0) return out;
  bool inside = false;
  Excursion e;
  std::size_t lastLow = 0;
  auto close = [&](std::size_t last) {
    e.last = last;
    for (std::size_t i = 1; i < kJointCount; ++i) e.away[i] /= float(e.far.size());
    e.awayNorm = std::sqrt(distance2(e.away, zeroJoints()));
    out.push_back(e);
    inside = false;
  };
  for (std::size_t t = 0; t < f.size(); ++t) {
    if (!inside && d[t] > kExpertPeakShare * largest) {
      inside = true;
      e = {};
      e.first = lastLow;
    }
    if (inside) {
      if (d[t] > kExpertPeakShare * largest) {
        for (std::size_t i = 1; i < kJointCount; ++i)
          if (counted(i)) e.away[i] += f[t][i] - start[i];
        e.far.push_back(t);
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
  const std::size_t n = std::min(features.size(), kRepStartPoseFrames);
  JointDirections start = zeroJoints();
  std::array<float, kRepStartPoseFrames> v{};
  for (std::size_t i = 1; i < kJointCount; ++i) {
    for (int c = 0; c < 3; ++c) {
      for (std::size_t t = 0; t < n; ++t) v[t] = features[t][i][c];
      start[i][c] = median(std::span(v).first(n));
    }
    const float norm = start[i].norm();
    start[i] = norm > 0 ? Vec3(start[i] / norm) : Vec3::Zero();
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

namespace {

// The axes of a model of `p` excursions per repetition: each excursion's mean displacement over
// its far part, averaged over the repetitions, scaled so that the expert's farthest frame along
// it is 1 (the mean over its repetitions).
void setAxes(RepetitionModel& m, std::span<const JointDirections> f, const JointDirections& start,
             const std::vector<Excursion>& ex, std::size_t p) {
  m.phases = p;
  const std::size_t reps = ex.size() / p;
  for (std::size_t k = 0; k < p; ++k) {
    JointDirections axis = zeroJoints();
    for (std::size_t r = 0; r < reps; ++r)
      for (std::size_t i = 0; i < kJointCount; ++i) axis[i] += ex[r * p + k].away[i] / float(reps);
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
    m.mirroredAxis[k] = mirrored(axis);
    m.axisPeak[k] = peak;
  }
  // Each limb's weight: its largest displacement along any axis, either side, over the largest.
  m.limbWeight.fill(0);
  float most = 0;
  for (std::size_t k = 0; k < p; ++k)
    for (std::size_t i = 0; i < kJointCount; ++i)
      if (counted(i)) {
        m.limbWeight[i] = std::max({m.limbWeight[i], m.axis[k][i].norm(), m.mirroredAxis[k][i].norm()});
        most = std::max(most, m.limbWeight[i]);
      }
  for (float& w : m.limbWeight) {
    w = most > 0 ? w / most : 0.0f;
    if (w < kWorkedLimbShare) w = 0;  // a limb the expert holds, or that only jitters
  }
  // The expert's reach: the largest running median of the worked distance, as the counter reads
  // it (from after the start pose's frames).
  m.reachPeak = 0;
  std::array<float, kSignalMedianFrames> last{};
  for (std::size_t t = kRepStartPoseFrames; t < f.size(); ++t) {
    const std::size_t read = t - kRepStartPoseFrames;
    last[read % kSignalMedianFrames] = workedDistance(f[t], start, m.limbWeight);
    std::array<float, kSignalMedianFrames> v = last;
    m.reachPeak = std::max(m.reachPeak, median(std::span(v).first(std::min(read + 1, kSignalMedianFrames))));
  }
}

}  // namespace

std::size_t RepetitionModel::shortestOwnPeriod() const noexcept {
  std::array<float, kMaxRepetitionPhases + 1> lengths{};
  std::size_t n = 0;
  for (const RepetitionRange& r : expert)
    if (n < lengths.size()) lengths[n++] = float(r.last - r.first + 1);
  if (n == 0) return kOwnMinPeriodFrames;
  return std::max(kOwnMinPeriodFrames,
                  static_cast<std::size_t>(kOwnPeriodShare * median(std::span(lengths).first(n))));
}

Result<RepetitionModel> findRepetitions(std::span<const Skeleton> expert) {
  if (expert.size() < 2 * kRepStartPoseFrames)
    return fail(ErrorCode::BadInput, "the expert's recording is too short for repetitions");
  const std::vector<JointDirections> f = poseFeatures(expert);
  const JointDirections start = startPose(f);
  float largest = 0;
  const std::vector<Excursion> ex = excursions(f, start, largest);
  if (ex.empty()) return fail(ErrorCode::Refused, "the expert does not move: no repetition");
  RepetitionModel m;
  m.returnDistance = kExpertReturnShare * largest;
  const std::size_t p = period(ex);
  bool whole = p > kMaxRepetitionPhases;
  if (!whole) {
    // The expert's repetitions and their ranges, measured as a user's are; where the counter
    // does not find the repetitions the excursions make (a noisy recording's excursions that do
    // not repeat), the recording is one repetition.
    setAxes(m, f, start, ex, p);
    whole = true;
    // Back near the start pose where that finds every repetition of the expert's, each ended
    // inside the recording; else also back along the axis (a recording cut before the return,
    // as one repetition cut from a longer take).
    for (bool alongAxis : {true, false}) {
      m.backAlongAxis = alongAxis;
      RepetitionCounter counter;
      counter.configure(m, ex.size() + 1, 0);
      for (const Skeleton& s : expert) counter.push(s);
      const std::size_t halves = counter.halves();
      const bool cut = counter.finish(true);  // the expert's recording holds whole repetitions
      // Along the axis only where no excursion of the expert's is half of one (a pose held
      // partway, as a horse stance's step before it sinks, is not a repetition's return).
      if (counter.count() == ex.size() / p && (alongAxis ? halves == 0 : !cut)) {
        whole = false;
        m.expert.assign(counter.repetitions().begin(), counter.repetitions().end());
        m.target = counter.meanRange();
        m.excursionFrames = counter.typicalExcursionFrames();
        break;
      }
    }
  }
  if (whole) {
    Excursion all = ex.front();
    all.last = ex.back().last;
    for (std::size_t k = 1; k < ex.size(); ++k)
      for (std::size_t i = 1; i < kJointCount; ++i) all.away[i] += ex[k].away[i];
    for (std::size_t i = 1; i < kJointCount; ++i) all.away[i] /= float(ex.size());
    for (std::size_t k = 1; k < ex.size(); ++k)
      all.far.insert(all.far.end(), ex[k].far.begin(), ex[k].far.end());
    setAxes(m, f, start, {all}, 1);
    m.backAlongAxis = true;
    AngleSmoother smoother;
    AngleExtent extent;
    for (const Skeleton& s : expert) extent.add(smoother.push(motionAngles(s)));
    m.expert = {{0, expert.size() - 1, extent.ranges()}};
    m.target = extent.ranges();
  }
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
  counter.configure(model, user.size() / 2 + 1, user.size());
  OwnMotion tally;  // the live tally's copy of the person's motion
  tally.configure(user.size());
  RecordingRepetitions out;
  out.live.reserve(user.size());
  for (const Skeleton& s : *body) {
    counter.push(s);
    tally.push(counter.ownPose());
    if (counter.frames() % kLiveTallyFrames == 0)
      counter.settle(reconciledCount(model, counter.expertCount(),
                                     tally.repeats(true, model.shortestOwnPeriod()), true));
    out.live.push_back(counter.count());
  }
  out.halves = counter.halves();
  counter.finish();
  out.count = counter.count();
  out.own = counter.ownRepeats();
  out.expertCount = counter.expertCountAtEnd();
  out.repetitions.assign(counter.repetitions().begin(), counter.repetitions().end());
  out.meanRange = counter.meanRange();
  return out;
}

void RepetitionCounter::configure(const RepetitionModel& model, std::size_t maxRecorded,
                                  std::size_t ownFrames) {
  model_ = &model;
  recorded_.clear();
  recorded_.reserve(maxRecorded);
  ownFrames_ = ownFrames;
  own_.configure(ownFrames);
  angles_.clear();
  angles_.reserve(ownFrames);
  reset();
}

void RepetitionCounter::reset() noexcept {
  recorded_.clear();
  start_ = last_ = zeroJoints();
  frame_ = count_ = sure_ = phasesDone_ = nextPhase_ = repFirst_ = halves_ = 0;
  ownPose_ = zeroJoints();
  away_ = false;
  peak_.fill(0);
  peakReach_ = 0;
  progress_ = 0;
  valley_ = base_ = 0;  // the start pose's
  armAlong_ = kAxisProgress;
  smoother_.reset();
  signalFilled_ = signalNext_ = 0;
  farthestBefore_ = 0;
  anchored_ = false;
  recentCount_ = recentNext_ = 0;
  awaySince_ = 0;
  recentFrames_.fill(0);
  extent_.reset();
  rangeSum_.fill(0);
  rangedCount_ = 0;
  own_.reset();
  angles_.clear();
  ownRepeats_ = {};
  expertAtEnd_ = 0;
}

void RepetitionCounter::push(const Skeleton& s) noexcept {
  if (!model_ || model_->phases == 0) return;
  JointDirections f;
  productFeatures(s, f, weights_, frame_ > 0 ? &last_ : nullptr);
  last_ = f;
  ownPose_ = zeroJoints();
  for (std::size_t i = 0; i < kJointCount; ++i)
    if (counted(i)) ownPose_[i] = f[i];
  if (ownFrames_ > 0) own_.push(ownPose_);
  smoothed_ = smoother_.push(motionAngles(s));
  if (angles_.size() < angles_.capacity()) angles_.push_back(smoothed_);
  const MotionAngles& smoothed = smoothed_;
  extent_.add(smoothed);
  const std::size_t t = frame_++;
  if (t < kRepStartPoseFrames) {
    first_[t] = f;
    if (t + 1 == kRepStartPoseFrames) start_ = farPose_ = startPose(first_);
    return;
  }
  // The signals, each its running median over kSignalMedianFrames: distance, then the axes.
  // Signals: [0] the distance, [1, P] the progress along each axis, [P + 1, 2P] along each
  // mirrored axis.
  const std::size_t p = model_->phases;
  Signals raw{};
  raw[0] = model_->reachPeak > 0 ? workedDistance(f, start_, model_->limbWeight) / model_->reachPeak
                                 : 0.0f;
  for (std::size_t k = 0; k < p; ++k) {
    float dot = 0, other = 0;
    for (std::size_t i = 0; i < kJointCount; ++i) {
      if (!counted(i)) continue;
      dot += (f[i] - start_[i]).dot(model_->axis[k][i]);
      other += (f[i] - start_[i]).dot(model_->mirroredAxis[k][i]);
    }
    raw[k + 1] = model_->axisPeak[k] > 0 ? dot / model_->axisPeak[k] : 0.0f;
    raw[p + k + 1] = model_->axisPeak[k] > 0 ? other / model_->axisPeak[k] : 0.0f;
  }
  signals_[signalNext_] = raw;
  signalNext_ = (signalNext_ + 1) % kSignalMedianFrames;
  signalFilled_ = std::min(signalFilled_ + 1, kSignalMedianFrames);
  Signals now{};
  for (std::size_t k = 0; k <= 2 * p; ++k) {
    std::array<float, kSignalMedianFrames> v{};
    for (std::size_t i = 0; i < signalFilled_; ++i) v[i] = signals_[i][k];
    now[k] = median(std::span(v).first(signalFilled_));
  }
  float best = -std::numeric_limits<float>::infinity();
  for (std::size_t k = 0; k < 2 * p; ++k) {
    peak_[k] = std::max(peak_[k], now[k + 1]);
    best = std::max(best, now[k + 1]);
  }
  const float reach = now[0];
  progress_ = reach;
  if (recentCount_ == 0 && !away_) {
    if (!anchored_ && best > farthestBefore_) {
      farthestBefore_ = best;
      farPose_ = f;
    }
    if (best < -kRestBeyondShare) {
      // Further back than the start pose along every axis: the person was under way when the
      // recording started. The start pose follows them back to their rest; what they did before
      // counts once they leave it (or the recording ends), if it reached far enough from it.
      start_ = f;
      signalFilled_ = signalNext_ = 0;
      anchored_ = true;
      return;
    }
  }
  if (!away_) {
    // An excursion rises kCountedProgress above the valley it starts from (the start pose before
    // the first; after one, the lowest reach since it closed): a person who rests a little away
    // from where they started rises from there.
    valley_ = std::min(valley_, reach);
    if (reach - valley_ >= kCountedProgress && best >= armAlong_) {
      base_ = valley_;
      closeUnderWayAtStart();
      away_ = true;
      awaySince_ = t;
    }
    if (!away_) {  // an excursion's peaks are those since it left
      peak_.fill(0);
      peakReach_ = 0;
      return;
    }
  }
  peakReach_ = std::max(peakReach_, reach);
  // Back: near the start pose, or (a person who rests elsewhere between repetitions) back to
  // kBackShare of the excursion's rise above its valley.
  const bool back = reach < kExpertReturnShare ||
                    (model_->backAlongAxis && reach <= base_ + kBackShare * (peakReach_ - base_));
  if (!back) return;
  // Back sooner than kBriefExcursionShare of the expert's excursions: not a repetition but a
  // moment's motion on the way to one (the horse stance's foot lifted to step aside, where the
  // stance is narrow and its sinking reaches no further than twice the step).
  if (t - awaySince_ <
      static_cast<std::size_t>(kBriefExcursionShare * float(model_->excursionFrames))) {
    away_ = false;
    valley_ = std::numeric_limits<float>::infinity();
    peak_.fill(0);
    peakReach_ = 0;
    return;
  }
  if (closeExcursion()) {  // the next repetition's range starts from here
    extent_.reset();
    extent_.add(smoothed);
  }
}

bool RepetitionCounter::closeExcursion() noexcept {
  away_ = false;
  valley_ = std::numeric_limits<float>::infinity();
  // The excursion is the axis it went furthest along; the mirrored side only where it went
  // clearly further (marching's left lift is also the mirror of its right lift).
  const std::size_t p = model_->phases;
  const auto direct = static_cast<std::size_t>(
      std::distance(peak_.begin(), std::max_element(peak_.begin(), peak_.begin() + p)));
  const auto other = static_cast<std::size_t>(std::distance(
      peak_.begin(), std::max_element(peak_.begin() + p, peak_.begin() + 2 * p)));
  bool mirror = peak_[other] > kMirrorFactor * peak_[direct];
  std::size_t phase = mirror ? other - p : direct;
  // An excursion that went about as far along the phase the repetition under way expects next
  // as along its furthest (within kPhaseTieShare) is that one: the phases' axes can share most
  // of their motion (horse mane's two sides peak 0.94 along each other's), and through the
  // tracker a side's own part ties with the other's; marching's low lifts that never come back
  // between the legs make one excursion as far along both.
  if (phasesDone_ > 0 && (phase != nextPhase_ || mirror != mirror_)) {
    const float expected = peak_[(mirror_ ? p : 0) + nextPhase_];
    const float along = peak_[mirror ? other : direct];
    if (along > 0 && expected >= (1.0f - kPhaseTieShare) * along) {
      phase = nextPhase_;
      mirror = mirror_;
    }
  }
  const float furthest = peakReach_;
  const float peakAlong = std::max(peak_[direct], peak_[other]);
  peak_.fill(0);
  peakReach_ = 0;
  // A half repetition: short of kHalfShare of this person's own recent excursions.
  std::array<float, kTypicalExcursions> recent{};
  std::copy(recentPeaks_.begin(), recentPeaks_.end(), recent.begin());
  const float typical = recentCount_ ? median(std::span(recent).first(recentCount_)) : 0.0f;
  if (furthest < kHalfShare * typical) {
    ++halves_;
    phasesDone_ = 0;
    return false;
  }
  recentPeaks_[recentNext_] = furthest;
  recentFrames_[recentNext_] = frame_ - 1 - awaySince_;
  recentAxisPeaks_[recentNext_] = std::max(peakAlong, 0.0f);
  recentNext_ = (recentNext_ + 1) % kTypicalExcursions;
  recentCount_ = std::min(recentCount_ + 1, kTypicalExcursions);
  // Along the axis, a person whose own excursions fall short of the expert's arms at
  // kHalfShare of theirs (a reduced range is still a repetition).
  std::copy(recentAxisPeaks_.begin(), recentAxisPeaks_.end(), recent.begin());
  armAlong_ = std::min(kAxisProgress, kHalfShare * median(std::span(recent).first(recentCount_)));
  return excursionDone(phase, mirror);
}

bool RepetitionCounter::closeUnderWayAtStart() noexcept {
  if (!anchored_) return false;
  anchored_ = false;
  const float reached =
      model_->reachPeak > 0
          ? workedDistance(farPose_, start_, model_->limbWeight) / model_->reachPeak
          : 0.0f;
  if (reached < kCountedProgress) return false;
  peak_.fill(0);
  peak_[0] = farthestBefore_;  // how far it went along the axes, for armAlong_
  peakReach_ = reached;
  closeExcursion();
  peakReach_ = 0;
  extent_.reset();  // the next repetition's range starts from here
  extent_.add(smoothed_);
  return true;
}

bool RepetitionCounter::finish(bool countUnderWay) noexcept {
  const bool closed = closeAtEnd(countUnderWay);
  expertAtEnd_ = count_;
  if (ownFrames_ > 0) {
    ownRepeats_ = own_.repeats(false, model_->shortestOwnPeriod());
    count_ = reconciledCount(*model_, count_, ownRepeats_);
    if (count_ != expertAtEnd_) rangeOwnRepetitions();
  }
  count_ = std::max(count_, sure_);
  return closed;
}

std::size_t reconciledCount(const RepetitionModel& model, std::size_t count,
                            const OwnRepeats& own, bool underWay) noexcept {
  // Only motion that went as far as kCountedProgress of the expert's furthest, in the person's
  // own way, is a repetition: a person standing still repeats their jitter.
  const float expertFurthest = model.returnDistance / kExpertReturnShare;
  if (own.furthest < kCountedProgress * expertFurthest) return count;
  // The person's own motion repeats, and the expert's count agrees with neither of its counts:
  // the person's (the larger, as the expert's count misses, rarely adds).
  // While the session runs, only where both of them agree (a period under way is matched or
  // spanned a moment before it is the other).
  const std::size_t more = std::max(own.count, own.spanned);
  if (own.period > 0 && count != own.count && count != own.spanned && count < more &&
      (!underWay || own.count == own.spanned))
    count = more;
  // Whoever went that far did at least one, once the session is over (while it runs, they may
  // be on their way out).
  return underWay ? count : std::max<std::size_t>(count, 1);
}

bool RepetitionCounter::closeAtEnd(bool countUnderWay) noexcept {
  if (!away_) return closeUnderWayAtStart();
  if (!(countUnderWay || progress_ < kCountedProgress)) return false;
  closeExcursion();
  return true;
}

bool RepetitionCounter::excursionDone(std::size_t phase, bool mirror) noexcept {
  const std::size_t p = model_->phases;
  // (Re)start with this one where it is not the next of the repetition under way.
  if (phasesDone_ == 0 || phase != nextPhase_ || mirror != mirror_) phasesDone_ = 0;
  mirror_ = mirror;
  ++phasesDone_;
  nextPhase_ = (phase + 1) % p;
  if (phasesDone_ < p) return false;
  phasesDone_ = 0;
  ++count_;
  ++rangedCount_;
  const MotionAngles r = extent_.ranges();
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) rangeSum_[a] += r[a];
  if (recorded_.size() < recorded_.capacity()) recorded_.push_back({repFirst_, frame_ - 1, r});
  repFirst_ = frame_;
  return true;
}

void RepetitionCounter::rangeOwnRepetitions() noexcept {
  // The count is the person's own: the ranges are those of their own whole repetitions, each
  // over kOwnRangePeriods of the period from where it matched (a full cycle holds the
  // repetition's extremes whatever its phase), not of the excursions the expert's count closed (a
  // marcher's low lifts that never come back between the legs close one excursion, whose range is
  // not a repetition's).
  const auto starts = own_.wholeStarts();
  if (starts.empty() || ownRepeats_.period == 0) return;
  recorded_.clear();
  rangeSum_.fill(0);
  rangedCount_ = 0;
  const auto window = static_cast<std::size_t>(kOwnRangePeriods * float(ownRepeats_.period));
  for (const std::size_t first : starts) {
    const std::size_t end = std::min(angles_.size(), first + window);
    if (first >= end) continue;
    AngleExtent extent;
    for (std::size_t t = first; t < end; ++t) extent.add(angles_[t]);
    const MotionAngles r = extent.ranges();
    for (std::size_t a = 0; a < kMotionAngleCount; ++a) rangeSum_[a] += r[a];
    ++rangedCount_;
    if (recorded_.size() < recorded_.capacity()) recorded_.push_back({first, end - 1, r});
  }
}

std::size_t RepetitionCounter::typicalExcursionFrames() const noexcept {
  std::array<float, kTypicalExcursions> lasted{};
  for (std::size_t k = 0; k < recentCount_; ++k) lasted[k] = float(recentFrames_[k]);
  return recentCount_ ? static_cast<std::size_t>(median(std::span(lasted).first(recentCount_))) : 0;
}

MotionAngles RepetitionCounter::meanRange() const noexcept {
  MotionAngles m{};
  for (std::size_t a = 0; a < kMotionAngleCount; ++a)
    m[a] = rangedCount_ > 0 ? rangeSum_[a] / float(rangedCount_) : 0.0f;
  return m;
}

}  // namespace tandem
