#include "loop/repetition_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::loop {

void RepetitionStage::configure(std::span<const Routine> routines) {
  models_.clear();
  counters_.clear();
  // The models first: each counter keeps a pointer to its own.
  for (const Routine& r : routines) {
    auto m = expertRepetitions(r.frames);
    models_.push_back(m && m->repetitions() > 0 ? std::optional(std::move(*m)) : std::nullopt);
  }
  counters_.resize(routines.size());
  for (std::size_t k = 0; k < routines.size(); ++k)
    if (models_[k]) counters_[k].configure(*models_[k], kRangesKept);
  tally_.configure(kOwnMotionFrames);
  selected_ = 0;
}

void RepetitionStage::onFrame(FrameContext& frame, LoopContext&) noexcept {
  if (!inSession_ || !counting()) return;
  RepetitionCounter& counter = counters_[selected_];
  if (frame.graded) {
    counter.push(*frame.user);
    tally_.push(counter.ownPose());
    if (counter.frames() % kLiveTallyFrames == 0) tally_.offer(*model(), counter.expertCount());
  }
  if (const auto sure = tally_.take()) counter.settle(*sure);
}

void RepetitionStage::onActions(kiosk::Actions a, std::int64_t, LoopContext& loop) noexcept {
  using kiosk::Action;
  if (a.has(Action::NextRoutine))
    selected_ = std::min(loop.session.selected, counters_.empty() ? 0 : counters_.size() - 1);
  if (a.has(Action::BeginSession)) {
    inSession_ = true;
    if (counting()) counters_[selected_].reset();
    tally_.begin();
  }
  // EndSession: closing(), called by the grading stage before it hands the close over.
  if (a.has(Action::AbandonSession)) {
    inSession_ = false;
    tally_.end();
  }
}

void RepetitionStage::closing() noexcept {
  if (!inSession_) return;
  inSession_ = false;
  tally_.end();
  countAtEnd_ = counted();
  closingRoutine_ = selected_;
  closing_ = true;
}

void RepetitionStage::closeOffLoop() noexcept {
  if (closing_ && closingRoutine_ < models_.size() && models_[closingRoutine_])
    counters_[closingRoutine_].finish();
}

void RepetitionStage::closed(SessionOutcome& outcome) noexcept {
  if (!closing_) return;
  closing_ = false;
  outcome.reps = store::SessionReps{};
  if (closingRoutine_ >= models_.size() || !models_[closingRoutine_]) return;
  const RepetitionModel* m = &*models_[closingRoutine_];
  const RepetitionCounter& c = counters_[closingRoutine_];
  store::SessionReps& r = outcome.reps;
  r.counted = static_cast<std::uint32_t>(c.count());
  r.target = static_cast<std::uint32_t>(m->repetitions());
  const MotionAngles reached = c.meanRange();
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    if (!m->worked[a]) continue;
    r.rangeTarget[a] = m->target[a];
    // No repetition counted: nothing reached (0, not unknown: the person did not do one).
    r.reached[a] = std::isfinite(reached[a]) ? reached[a] : 0.0f;
  }
  r.mainAngle = static_cast<std::uint8_t>(m->mainAngle);
  const auto kept = c.repetitions().first(std::min(c.repetitions().size(), store::kRepetitionsKept));
  r.kept = static_cast<std::uint32_t>(kept.size());
  for (std::size_t k = 0; k < kept.size(); ++k)
    for (std::size_t a = 0; a < kMotionAngleCount; ++a)
      r.perRepetition[k][a] = m->worked[a] ? kept[k].range[a] : std::numeric_limits<float>::quiet_NaN();
}

}  // namespace tandem::loop
