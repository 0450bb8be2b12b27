#include "loop/cue_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace tandem::loop {
namespace {

// Through the box's body tracker where any sensor gives depth images (its skeletons are the
// tracker's), else from the sources' own skeletons.
coaching::SessionSource sourceOf(const LoopContext& loop) noexcept {
  for (const FrameSource* s : loop.ports.sources)
    if (s != nullptr && s->level() == SourceLevel::Depth) return coaching::SessionSource::Tracker;
  return coaching::SessionSource::Skeletons;
}

}  // namespace

Result<void> CueStage::configure(std::span<const Routine> routines) {
  if (routines.empty()) return fail(ErrorCode::NotFound, "no routine to coach");
  routines_ = routines;
  stillCost_.clear();
  skeletonFloor_.clear();
  trackerFloor_.clear();
  authored_.clear();
  motion_.clear();
  std::size_t longest = 0;
  for (const Routine& r : routines) longest = std::max(longest, r.frames.size());
  liveByFrame_.assign(longest, JointCosts{});
  for (const Routine& r : routines) {
    auto c = coaching::scoreYardstick(r);  // C_still, or with the takes' spread
    if (!c) return fail(c.error().code, "routine '" + r.id + "': " + c.error().message);
    stillCost_.push_back(*c);
    for (auto source : {coaching::SessionSource::Skeletons, coaching::SessionSource::Tracker}) {
      auto floor = coaching::scoreFloor(r, source);
      if (!floor)
        return fail(floor.error().code, "routine '" + r.id + "': " + floor.error().message);
      (source == coaching::SessionSource::Tracker ? trackerFloor_ : skeletonFloor_)
          .push_back(*floor);
    }
    std::vector<coaching::AuthoredCue> own;
    for (const RoutineCue& rc : r.cues) own.push_back({rc.limb, rc.kind, rc.text});
    authored_.push_back(std::move(own));
    motion_.push_back(coaching::routineMotion(r.frames, r.steps));
  }
  select(0);
  return {};
}

void CueStage::select(std::size_t routine) noexcept {
  selected_ = std::min(routine, routines_.size() - 1);
  const Routine& r = routines_[selected_];
  coach_.setRoutine(r.steps, r.frames.size(), authored_[selected_], &motion_[selected_]);
}

void CueStage::begin(std::int64_t nowUs) noexcept {
  coach_.reset(nowUs);
  coach_.setTrackerFloor(scoreFloor(source_));  // a limb within it is not told
  const Routine& r = routines_[selected_];
  coach_.setTrackerLiveFloor(source_ == coaching::SessionSource::Tracker
                                 ? std::span<const JointCosts>(r.trackerLiveFloor)
                                 : std::span<const JointCosts>{});
  for (std::size_t k = 0; k < r.frames.size(); ++k)
    liveByFrame_[k].fill(std::numeric_limits<float>::quiet_NaN());
  logged_ = overflow_ = 0;
  startUs_ = nowUs;
  score_ = 0;
  rankingCosts_.fill(0.0f);
  costAboveFloor_ = 0;
  step_ = stepFrames_ = 0;
  stepCostSum_.fill(0);
  stepScore_ = -1;
  momentOf_ = coaching::Cue{};
  momentScore_ = 1;
}

void CueStage::push(const Skeleton& user, const GradingStage& grading,
                    std::int64_t nowUs) noexcept {
  const Routine& r = routines_[selected_];
  const std::size_t match = std::min(grading.matchedExpertFrame(), r.frames.size() - 1);
  grading.liveScores(live_);
  scoreStep(r, match, grading);
  const JointCosts* liveCosts = &grading.liveJointCosts();  // against the tracker's floor
  if (std::isfinite(grading.liveCost())) {
    JointCosts& at = liveByFrame_[match];
    for (std::size_t j = 0; j < kJointCount; ++j)
      at[j] = std::isnan(at[j]) ? (*liveCosts)[j] : std::max(at[j], (*liveCosts)[j]);
  }
  const coaching::CoachFrame f{user, r.frames[match], live_, match, nowUs, liveCosts};
  const bool gave = coach_.update(f);
  keepErrorMoment(user, r.frames[match]);
  if (!gave) return;
  if (logged_ < log_.size())
    log_[logged_++] = coach_.current();
  else
    ++overflow_;
}

void CueStage::keepErrorMoment(const Skeleton& user, const Skeleton& expert) noexcept {
  const coaching::Cue& a = coach_.mainAdvice();
  if (a.empty() || a.limb >= kLimbCount || std::isnan(live_[a.limb])) return;
  const bool same = a.kind == momentOf_.kind && a.limb == momentOf_.limb;
  if (same && live_[a.limb] >= momentScore_) return;
  momentOf_ = a;
  momentScore_ = live_[a.limb];
  moment_.user = user;
  moment_.expert = expert;
}

void CueStage::scoreStep(const Routine& r, std::size_t match,
                         const GradingStage& grading) noexcept {
  constexpr std::size_t kShownAfterFrames = 30;  // a mean over fewer frames is the warping's noise
  const RoutineStep* st = r.stepAt(match);
  if (st == nullptr && !r.steps.empty()) return;  // between steps: the last step's stays
  const std::size_t step = st == nullptr ? 0 : static_cast<std::size_t>(st - r.steps.data());
  if (step != step_) {
    step_ = step;
    stepFrames_ = 0;
    stepCostSum_.fill(0);
  }
  if (!std::isfinite(grading.liveCost())) return;
  const JointCosts& live = grading.liveJointCosts();
  for (std::size_t j = 0; j < kJointCount; ++j) stepCostSum_[j] += live[j];
  ++stepFrames_;
  if (stepFrames_ >= kShownAfterFrames) {
    // The step's mean per joint, above the floor the session's score is measured above.
    JointCosts mean{};
    for (std::size_t j = 0; j < kJointCount; ++j)
      mean[j] = static_cast<float>(stepCostSum_[j] / static_cast<double>(stepFrames_));
    stepScore_ = coaching::sessionScore(coaching::costAboveFloor(mean, scoreFloor(source_)),
                                        stillCost_[selected_]);
  }
}

void CueStage::finish(const JointCosts& rankingCosts, std::size_t worstLimb,
                      coaching::SessionSource source) noexcept {
  rankingCosts_ = rankingCosts;
  costAboveFloor_ = coaching::costAboveFloor(rankingCosts, scoreFloor(source));
  score_ = coaching::sessionScore(costAboveFloor_, stillCost_[selected_]);
  fallback_ = coaching::Cue{};
  if (score_ >= coaching::kExcellentFrom || worstLimb >= kLimbCount) return;
  // No error lasted long enough to be told live: the limb the closed grading found worst.
  char words[coaching::CueText::kRoom + 1];
  std::snprintf(words, sizeof words, "Follow the expert's %.*s",
                static_cast<int>(limbName(worstLimb).size()), limbName(worstLimb).data());
  fallback_.kind = coaching::CueKind::None;
  fallback_.limb = worstLimb;
  fallback_.words.assign(words);
}

void CueStage::onFrame(FrameContext& frame, LoopContext&) noexcept {
  if (frame.graded) push(*frame.user, grading_.grader(), frame.nowUs);
}

void CueStage::onActions(kiosk::Actions a, std::int64_t nowUs, LoopContext& loop) noexcept {
  using kiosk::Action;
  if (a.has(Action::NextRoutine)) select(loop.session.selected);
  if (a.has(Action::BeginSession)) {
    source_ = sourceOf(loop);
    begin(nowUs);
  }
}

// The grading worker closed the session (SessionKeeper::scored, before it is stored): its score
// and advice.
int CueStage::scoreClosedSession(const GradingStage& grading, LoopContext& loop) noexcept {
  finish(grading.rankingCosts(), loop.session.outcome.worstLimbs[0], source_);
  return score();
}

std::size_t CueStage::steps() const noexcept {
  return routines_[selected_].steps.size();
}

}  // namespace tandem::loop
