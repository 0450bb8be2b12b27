#pragma once
// Grading in the loop (SPEC §1 step 6, §7.1): the one place the loop uses core/grading.hpp. Every
// routine's expert features (product features, confidences and noise floor) are made at
// configure; a session then resets the grader and selects one. The colours are the live scores
// (open end, forgetting factor; grey until graded); the result is closed at the expert's end by
// finish(), against each of the routine's takes of the expert, combined as gradeAgainstTakes()
// combines them (TakeCombiner: the session cost the mean over the takes, the limb scores the
// nearest take's, ties the first); the live colours follow the first.
// Budget (SPEC §11): full-width IDTW over 5,400 expert frames plus limb scores well under 100 us.
// \context configure() at start (allocates); the rest from the loop (no allocation).

#include <array>
#include <span>
#include <vector>

#include "core/grading.hpp"
#include "core/routine.hpp"

namespace tandem::loop {

class GradingStage {
 public:
  Result<void> configure(std::span<const Routine> routines, std::size_t window);
  // Selects a routine for the next session and resets the grader.
  void select(std::size_t routine) noexcept;
  // A frame of the countdown (the user standing in the start pose, in the body frame); the last
  // kStillFrames are kept. reset() measures the session's noise floor on them (SPEC §7.1: what
  // sensor noise does to each limb, measured on this user standing still): per feature, the
  // stillest of their one-second windows. Without such frames the typical noise is used.
  static constexpr std::size_t kStillFrames = 90;  // the 3 s countdown at 30 Hz
  void observeStill(const Skeleton& userInBodyFrame) noexcept;
  // Starts a session: the noise floor from the frames observed since the last reset, then a
  // fresh grader.
  void reset() noexcept;
  const FeatureNoise& userNoise() const noexcept { return grader_.userNoise(); }
  void push(const Skeleton& userInBodyFrame) noexcept;

  std::size_t pushed() const noexcept { return pushed_; }
  // Scores to colour the user by; kUngraded (NaN) where a limb was not graded yet.
  void liveScores(std::array<float, kLimbCount>& out) const noexcept;
  // The live joint costs (with forgetting) summed as the session cost is; NaN before a frame.
  float liveCost() const noexcept;
  // The same per joint (their sum is liveCost()); meaningful once a frame was pushed.
  const JointCosts& liveJointCosts() const noexcept { return grader_.liveCosts(); }
  // The n lowest live scores among the graded limbs, worst first (the session's hint).
  std::size_t worstLiveLimbs(std::span<std::size_t> out) const noexcept;
  // Closes the session at the expert's end (SPEC §7.1): sessionCost(), limbScores() and
  // worstLimbs() are the closed values from then on.
  void finish() noexcept;
  float sessionCost() const noexcept { return closedCost_; }
  const LimbScores& limbScores() const noexcept { return closed_; }
  const JointCosts& jointCosts() const noexcept { return closedD_; }
  // The session cost's terms per joint (the mean over the takes; they sum to sessionCost()).
  const JointCosts& rankingCosts() const noexcept { return closedRanking_; }
  // The n lowest closed scores, worst first.
  std::size_t worstLimbs(std::span<std::size_t> out) const noexcept;
  std::size_t matchedExpertFrame() const noexcept { return grader_.idtw().bestExpertFrame(); }

 private:
  void measureUserNoise() noexcept;

  Grader grader_;
  std::vector<RoutineFeatures> features_;  // per routine, its first take
  // The routines' further takes (per routine), graded by replaying the session's frames (kept in
  // session_, fixed capacity) through another grader at finish().
  std::vector<std::vector<RoutineFeatures>> moreTakes_;
  Grader takeGrader_;
  std::vector<Skeleton> session_;
  std::size_t sessionFrames_ = 0;
  std::vector<Sensitivity> nu_;
  std::size_t selected_ = 0;
  std::size_t pushed_ = 0;
  std::vector<Skeleton> still_;  // ring of the countdown's frames (capacity kStillFrames)
  std::size_t stillNext_ = 0, stillCount_ = 0;
  LimbScores closed_{};
  JointCosts closedD_{};
  JointCosts closedRanking_{};
  float closedCost_ = 0;
};

}  // namespace tandem::loop
