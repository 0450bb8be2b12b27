#include "core/coaching/coach.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::coaching {

namespace {

constexpr std::size_t kNearEnd = 5;  // the open end rarely reaches a step's very last frame

// Two corrections of one arm, leg or trunk that differ in the segment, the direction or the
// sides: the same fault seen differently from frame to frame (a swinging arm tracked from depth
// is off most now at the elbow, now at the wrist; its upper arm forward in one frame, moving in
// the next; the other arm off alike in some frames only).
bool sameFault(const Cue& a, const Cue& b) noexcept {
  return a.priority == CuePriority::Correction && b.priority == CuePriority::Correction &&
         !a.empty() && !b.empty() && !a.sameAs(b) && chainTop(a.limb) != kNoLimb &&
         chainTop(a.limb) == chainTop(b.limb);
}

bool seenWell(const Skeleton& s, std::size_t limb) noexcept {
  return s.state[limbChild(limb)] == TrackingState::Tracked &&
         s.state[limbParent(limb)] == TrackingState::Tracked;
}

}  // namespace

bool Coach::withinTrackerFloor(const CoachFrame& f, std::size_t limb) const noexcept {
  if (f.liveCosts == nullptr) return false;
  std::size_t joint = limbChild(limb);
  if (joint == index(Joint::HipRight)) joint = index(Joint::HipLeft);  // the pelvis, graded once
  // At the matched frame where the routine carries the floor per frame (coach.hpp).
  const JointCosts& floor = f.expertFrame < liveFloor_.size() ? liveFloor_[f.expertFrame] : floor_;
  return floor[joint] > 0 && (*f.liveCosts)[joint] <= floor[joint];
}

bool Coach::isOff(const CoachFrame& f, std::size_t limb) const noexcept {
  const float z = f.liveScores[limb];
  return !std::isnan(z) && z < kOffBelow && !withinTrackerFloor(f, limb);
}

// The limb's error shows in the pose now (errors_ of this frame): the limb, or the one it is
// named by, at least kMinNamedDegrees off the expert's.
bool Coach::showsError(std::size_t limb) const noexcept {
  const std::size_t named = limbToName(errors_, limb);
  return errors_[limb].degrees >= kMinNamedDegrees ||
         (named < kLimbCount && errors_[named].degrees >= kMinNamedDegrees);
}

// Each arm's, leg's and trunk's second (coach.hpp): the time its error showed as this frame's
// correction c, for as long as some limb of it stays off.
void Coach::countChains(const CoachFrame& f, const Cue& c) noexcept {
  std::array<bool, kLimbCount> offNow{};
  for (std::size_t l = 0; l < kLimbCount; ++l)
    if (isOff(f, l)) offNow[chainTop(l)] = true;
  for (std::size_t t = 0; t < kLimbCount; ++t) {
    if (offNow[t]) {
      chainOffSeenUs_[t] = f.nowUs;
      chainOff_[t] = true;
    } else if (chainOff_[t] && f.nowUs - chainOffSeenUs_[t] > kFlickerUs) {
      chainOff_[t] = false;
      chainShownUs_[t] = 0;
      chainKindUs_[t].fill(0);
    }
  }
  const std::size_t shown =
      !c.empty() && c.priority == CuePriority::Correction ? chainTop(c.limb) : kNoLimb;
  if (shown != kNoLimb && chainOff_[shown] && shown == lastShownChain_) {
    chainShownUs_[shown] += f.nowUs - lastUpdateUs_;
    chainKindUs_[shown][static_cast<std::size_t>(c.kind)] += f.nowUs - lastUpdateUs_;
  }
  lastShownChain_ = shown;
}

// The pending correction's second (coach.hpp): its chain's, with the time the other side's
// showed the same kind of error while both stayed off.
std::int64_t Coach::pendingShownUs(bool* bothSides) const noexcept {
  const std::size_t t = chainTop(pending_.limb);
  const std::size_t m = mirrorLimb(t);
  const std::int64_t other = m != t && chainOff_[t] && chainOff_[m]
                                 ? chainKindUs_[m][static_cast<std::size_t>(pending_.kind)]
                                 : 0;
  if (bothSides != nullptr) *bothSides = other > 0;
  return chainShownUs_[t] + other;
}

void Coach::setRoutine(std::span<const RoutineStep> steps, std::size_t frames,
                       std::span<const AuthoredCue> authored,
                       const RoutineMotion* motion) noexcept {
  motion_ = motion != nullptr && !motion->empty() ? motion : nullptr;
  steps_ = steps;
  frames_ = frames;
  authored_ = authored;
}

void Coach::reset(std::int64_t nowUs) noexcept {
  current_ = pending_ = advice_ = Cue{};
  pendingSinceUs_ = pendingSeenUs_ = pendingOwnSeenUs_ = nowUs;
  lastNewUs_ = shownUs_ = lastCorrectionUs_ = nowUs;
  anyCue_ = false;
  correctedInStep_ = false;
  praiseDue_ = praiseLast_ = false;
  stepErrorUs_ = stepOffUs_ = 0;
  lastUpdateUs_ = startUs_ = nowUs;
  stepsDone_ = nextStep_ = 0;
  correctionsGiven_ = 0;
  matchCount_ = 0;
  for (auto& a : adviceFrames_) a.fill(0);
  for (auto& a : bothFrames_) a.fill(0);
  chainFrames_.fill(0);
  chainShownUs_.fill(0);
  chainOffSeenUs_.fill(nowUs);
  chainOff_.fill(false);
  for (auto& k : chainKindUs_) k.fill(0);
  lastShownChain_ = kNoLimb;
}

Cue Coach::candidate(const CoachFrame& f) noexcept {
  Cue c;
  std::size_t worst = kNoLimb;
  for (std::size_t l = 0; l < kLimbCount; ++l) {
    const float z = f.liveScores[l];
    if (std::isnan(z) || z >= kOffBelow) continue;
    if (worst == kNoLimb || z < f.liveScores[worst]) worst = l;
  }
  if (f.nowUs - startUs_ < kWarmUpUs) return c;
  if (worst == kNoLimb) return paceCandidate(f);
  limbErrors(f.user, f.expert, errors_);
  // A limb within the tracker's floor is not named for another's error either: the expert seen
  // through the tracker is off as much there (horse mane's correct person 3 at depth: its right
  // foot above its floor, the thigh the chain names within its own, told "Bend your right knee
  // and sink lower").
  LimbFlags withinFloor{};
  for (std::size_t l = 0; l < kLimbCount; ++l) withinFloor[l] = withinTrackerFloor(f, l);
  worst = backFirst(f, worst, withinFloor);
  std::size_t named = limbToName(errors_, worst, &withinFloor);
  // The head sits on the back: a neck off the way the upper back was named off earlier in the
  // session is the back's lean still, where the back reads less at the moment (tracked from
  // depth, the press's second lean showed at the neck alone in its first second and was told
  // "Keep your head level" after "Keep your back straight").
  constexpr std::size_t kUpperBack = 1;
  if (named < kLimbCount && bodyPartOf(named) == BodyPart::Head &&
      adviceFrames_[kUpperBack][static_cast<std::size_t>(errorKind(named, errors_[named]))] > 0)
    named = kUpperBack;
  // (also a hand's or foot's error, named by its forearm or shin within the floor)
  if (named == kNoLimb || withinFloor[named]) return c;
  // The back named for the neck it carries may lean less than kMinNamedDegrees in each of its
  // segments (cue_rules.hpp): then its lean is read at the neck.
  const bool readAtNeck = bodyPartOf(named) == BodyPart::Back &&
                          bodyPartOf(worst) == BodyPart::Head &&
                          errors_[named].degrees < kMinNamedDegrees;
  const std::size_t shown = readAtNeck ? worst : named;
  if (errors_[shown].degrees < kMinNamedDegrees) return c;
  // Within the tracker's floor the error is not the person's (coach.hpp): no error at all.
  if (withinTrackerFloor(f, worst)) return c;
  // Only while the limb is seen well: a guessed (Inferred) joint's error is the tracker's.
  if (!seenWell(f.user, named)) {
    c.limb = named;  // a candidate that is neither told nor forgotten
    return c;
  }
  c.kind = movingWhenStill(f, named)
               ? CueKind::Moving
               : errorKind(shown, readAtNeck ? errors_[shown] : toldError(errors_, shown));
  c.limb = named;
  c.bothSides = mirroredToo(errors_, named, c.kind);
  c.priority = CuePriority::Correction;
  wordCue(c, f.expert, authored_);
  return c;
}

// The back before the limbs it carries (coach.hpp): the trunk (a back segment, or the neck the
// chain names as the back's lean) off above its floor with its error showing is the frame's
// limb to name, however much lower the grading scores an arm or a leg.
std::size_t Coach::backFirst(const CoachFrame& f, std::size_t worst,
                             const LimbFlags& withinFloor) const noexcept {
  if (worst < kLimbCount && bodyPartOf(limbToName(errors_, worst, &withinFloor)) == BodyPart::Back)
    return worst;
  // Limb l ends at joint limbChild(l) = l + 1: the lower back at the spine, the neck at the head.
  constexpr std::size_t kLowerBack = index(Joint::Spine) - 1, kNeck = index(Joint::Head) - 1;
  std::size_t trunk = kNoLimb;
  for (std::size_t l = kLowerBack; l <= kNeck; ++l) {
    if (!isOff(f, l)) continue;
    const std::size_t named = limbToName(errors_, l, &withinFloor);
    if (named >= kLimbCount || bodyPartOf(named) != BodyPart::Back || withinFloor[named]) continue;
    if (std::max(errors_[l].degrees, errors_[named].degrees) < kMinNamedDegrees) continue;
    if (trunk == kNoLimb || f.liveScores[l] < f.liveScores[trunk]) trunk = l;
  }
  return trunk == kNoLimb ? worst : trunk;
}

Cue Coach::paceCandidate(const CoachFrame& f) const noexcept {
  Cue c;
  if (motion_ == nullptr || matchCount_ < kPaceWindowFrames || frames_ == 0) return c;
  const std::size_t newest = matches_[(matchCount_ - 1) % kPaceWindowFrames];
  const std::size_t oldest = matches_[matchCount_ % kPaceWindowFrames];
  // The open end waits in the start pose and stops at the routine's end: the middle only. It
  // waits alike just before a hold, where the expert slows into a pose that the hold's frames all
  // share: the expert must move on for kMargin frames past the newest match too (the vertical
  // press's match stood at frames 57-59 for over a second before its hold at the top from frame
  // 61, seen from depth, and a correct person was told "Speed up a little").
  constexpr std::size_t kMargin = 15;
  if (oldest < kMargin || newest + kMargin >= frames_ || newest < oldest) return c;
  if (!motion_->movesThroughout(oldest, newest + kMargin)) return c;
  // Off the pace in each half of the window, not only over the whole: a path that waited a
  // second and then went on at the expert's pace (a person who set off after the expert did, or
  // a match held back by a moment's tracking) has a slope under kTooSlowSlope over the window,
  // a slow person throughout.
  const auto slopeOf = [&](std::size_t from, std::size_t to) {  // window positions, from < to
    const std::size_t a = matches_[(matchCount_ + from) % kPaceWindowFrames];
    const std::size_t b = matches_[(matchCount_ + to) % kPaceWindowFrames];
    return (static_cast<float>(b) - static_cast<float>(a)) / static_cast<float>(to - from);
  };
  constexpr std::size_t kHalf = kPaceWindowFrames / 2;
  const float whole = slopeOf(0, kPaceWindowFrames - 1);
  const float first = slopeOf(0, kHalf), second = slopeOf(kHalf, kPaceWindowFrames - 1);
  if (whole > kTooFastSlope && first > kTooFastSlope && second > kTooFastSlope)
    c.kind = CueKind::TooFast;
  else if (whole < kTooSlowSlope && first < kTooSlowSlope && second < kTooSlowSlope)
    c.kind = CueKind::TooSlow;
  else
    return c;
  c.priority = CuePriority::Pace;
  wordCue(c, f.expert);
  return c;
}

bool Coach::movingWhenStill(const CoachFrame& f, std::size_t limb) const noexcept {
  if (motion_ == nullptr || matchCount_ < kMotionWindowFrames) return false;
  if (!motion_->stillAt(f.expertFrame, limb)) return false;
  // A swing, not a pose held wrong: the limb's motion in the last second at least its offset
  // from the expert now.
  const float spread = directionSpreadDegrees(userDirections_[limb]);
  return spread >= kMovingDegrees && spread >= errors_[limb].degrees;
}

void Coach::countAdvice(const Cue& c, const Skeleton& expert) noexcept {
  ++adviceFrames_[c.limb][static_cast<std::size_t>(c.kind)];
  if (c.bothSides) ++bothFrames_[c.limb][static_cast<std::size_t>(c.kind)];
  ++chainFrames_[chainTop(c.limb)];
  // The arm, leg or trunk off most often (one fault, seen at its segments and in its directions
  // by turns, as update() lets it last), then its segment and direction off most often; the
  // advice already kept wins a tie.
  std::size_t chain = chainTop(c.limb);
  std::size_t limb = c.limb;
  CueKind kind = c.kind;
  if (!advice_.empty() && chainFrames_[chainTop(advice_.limb)] >= chainFrames_[chain]) {
    chain = chainTop(advice_.limb);
    limb = advice_.limb;
    kind = advice_.kind;
  }
  const auto framesOf = [&](std::size_t l, CueKind k) {
    return adviceFrames_[l][static_cast<std::size_t>(k)];
  };
  for (std::size_t l = 0; l < kLimbCount; ++l) {
    if (chainTop(l) != chain) continue;
    for (std::size_t k = 0; k < kCueKindCount; ++k)
      if (adviceFrames_[l][k] > framesOf(limb, kind)) limb = l, kind = static_cast<CueKind>(k);
  }
  const bool same = !advice_.empty() && advice_.limb == limb && advice_.kind == kind;
  const bool now = limb == c.limb && kind == c.kind;
  if (same && !now) return;  // kept, worded where it was last the candidate
  advice_ = now ? c : Cue{};
  advice_.limb = limb;
  advice_.kind = kind;
  advice_.priority = CuePriority::Correction;
  // Both sides where most of its frames were.
  advice_.bothSides = 2 * bothFrames_[limb][static_cast<std::size_t>(kind)] >= framesOf(limb, kind);
  wordCue(advice_, expert, authored_);
}

bool Coach::give(const Cue& c, std::int64_t nowUs) noexcept {
  current_ = c;
  current_.timeUs = nowUs;
  lastNewUs_ = shownUs_ = nowUs;
  anyCue_ = true;
  return true;
}

void Coach::checkSteps(const CoachFrame& f) noexcept {
  bool ended = false, last = false;
  while (nextStep_ < steps_.size() && f.expertFrame + kNearEnd >= steps_[nextStep_].lastFrame) {
    ++nextStep_;
    ++stepsDone_;
    ended = true;
    last = nextStep_ == steps_.size();
  }
  if (steps_.empty() && f.nowUs - std::max(lastCorrectionUs_, lastNewUs_) >= kPraiseEveryUs)
    ended = true;
  if (!ended) return;
  const bool wellDone = !correctedInStep_ && stepOffUs_ < kOnsetUs;
  correctedInStep_ = false;
  stepErrorUs_ = stepOffUs_ = 0;
  praiseDue_ = wellDone && !(anyCue_ && f.nowUs - lastNewUs_ < kMinGapUs);
  praiseLast_ = last;
}

// A step done well is praised once no error is pending: neither showing nor held by its arm, leg
// or trunk still off (a step's end may fall between two lifts of a knee not lifted, each too
// short to spoil the step), and once no arm, leg or trunk whose error showed is still off, pending
// or not (tracked from depth, a marcher's knee not lifted was off between its lifts while a
// moment's error of the other leg took the pending place and was over: the step was praised,
// and the praise's gap held back the knee's cue). One that lasts a second takes the praise back.
void Coach::givePraiseDue(std::int64_t nowUs) noexcept {
  if (!praiseDue_ || shownNow(nowUs) || (!pending_.empty() && heldByItsChain()) || anErrorHeld())
    return;
  praiseDue_ = false;
  Cue praise;
  praise.kind = CueKind::Praise;
  praise.priority = CuePriority::Praise;
  praise.words.assign(praiseLast_ ? kLastPraiseText : kPraiseText);
  give(praise, nowUs);
}

bool Coach::update(const CoachFrame& f) noexcept {
  const std::int64_t now = f.nowUs;
  matches_[matchCount_ % kPaceWindowFrames] = f.expertFrame;
  for (std::size_t l = 0; l < kLimbCount; ++l)
    userDirections_[l][matchCount_ % kMotionWindowFrames] = limbDirection(f.user, l);
  ++matchCount_;
  const Cue shownBefore = current_;
  if (lastUpdateUs_ == 0) lastUpdateUs_ = now;

  const Cue c = candidate(f);
  const bool unseen = c.empty() && c.limb != kNoLimb;
  if (!c.empty()) {
    if (pending_.sameAs(c)) {
      pendingSeenUs_ = pendingOwnSeenUs_ = now;
      pending_.words = c.words;  // the expert's pose may change the words (a raised arm)
    } else if (sameFault(pending_, c)) {
      // One arm's (leg's, trunk's) error named differently from frame to frame: it has lasted
      // as long as the chain has been off. The advice kept is the newest for its segment, and
      // the most proximal segment's (limbToName's rule, over time) while it was named within
      // the last second.
      pendingSeenUs_ = now;
      if (c.limb == pending_.limb || chainAbove(c.limb, pending_.limb) ||
          now - pendingOwnSeenUs_ > kOnsetUs) {
        pending_ = c;
        pendingOwnSeenUs_ = now;
      }
    } else if (pending_.empty() || now - pendingSeenUs_ > kFlickerUs) {
      pending_ = c;
      pendingSinceUs_ = pendingSeenUs_ = pendingOwnSeenUs_ = now;
    }
    if (c.priority == CuePriority::Correction) countAdvice(c, f.expert);
  } else if (unseen) {
    // Not seen well: the error's time stands still.
    pendingSinceUs_ += now - pendingSeenUs_;
    pendingSeenUs_ = now;
  } else if (!pending_.empty() && now - pendingSeenUs_ > kFlickerUs && !heldByItsChain()) {
    pending_ = Cue{};
  }
  countChains(f, c);

  // Praise is for a step the grading found good: any limb off with its error showing counts
  // against it, told or not. Within the tracker's floor a limb is off as much as the expert seen
  // alike (coach.hpp).
  bool anyOff = false;
  if (now - startUs_ >= kWarmUpUs)
    for (std::size_t l = 0; l < kLimbCount && !anyOff; ++l) anyOff = isOff(f, l) && showsError(l);
  if (anyOff) stepOffUs_ += now - lastUpdateUs_;

  bool lasted = !pending_.empty() && now - pendingSinceUs_ >= kOnsetUs;
  if (!pending_.empty() && pending_.priority == CuePriority::Correction) {
    bool bothSides = false;
    lasted = pendingShownUs(&bothSides) >= kOnsetUs;
    // One fault of both legs (arms), shown by each in turn: told for both.
    if (lasted && bothSides && !pending_.bothSides && !pending_.sameAs(current_)) {
      pending_.bothSides = true;
      wordCue(pending_, f.expert, authored_);
    }
  }
  if (lasted && pending_.priority == CuePriority::Correction) {
    // An error that lasted a second within the step spoils its praise.
    stepErrorUs_ += now - lastUpdateUs_;
    correctedInStep_ = stepErrorUs_ >= kOnsetUs || correctedInStep_;
    lastCorrectionUs_ = now;
    praiseDue_ = false;
  }
  checkSteps(f);
  givePraiseDue(now);
  bool gave = !current_.sameAs(shownBefore) && current_.kind == CueKind::Praise;
  // Past the routine's end a correction comes too late to act on (coach.hpp).
  const bool over = frames_ > 0 && f.expertFrame + kNearEnd + 1 >= frames_;
  if (over && pending_.priority == CuePriority::Correction) lasted = false;
  if (lasted && !pending_.sameAs(current_) && (!anyCue_ || now - lastNewUs_ >= kMinGapUs)) {
    gave = give(pending_, now);
    if (pending_.priority == CuePriority::Correction) ++correctionsGiven_;
  } else if (!current_.empty() && now - shownUs_ >= kShowUs &&
             !(pending_.sameAs(current_) && shownNow(now))) {
    current_ = Cue{};  // said, read, and over
  } else if (!current_.empty() && pending_.sameAs(current_)) {
    current_.words = pending_.words;
  }
  lastUpdateUs_ = now;
  return gave;
}

}  // namespace tandem::coaching
