#pragma once
// Grading in the loop (SPEC §1 step 6, §7): the one place the loop uses core/grading.hpp, so a
// rework of the grader (live scores, grey until graded) changes this file only. Every routine's
// expert features are made at configure; a session then resets the grader and selects one.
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
  void reset() noexcept;
  void push(const Skeleton& userInBodyFrame) noexcept;

  std::size_t pushed() const noexcept { return pushed_; }
  // Scores to colour the user by; kUngraded (NaN) before any frame was graded.
  void liveScores(std::array<float, kLimbCount>& out) const noexcept;
  float sessionCost() const noexcept { return grader_.sessionCost(); }
  const LimbScores& limbScores() const noexcept { return grader_.limbScores(); }
  // The n lowest-scoring limbs, worst first.
  std::size_t worstLimbs(std::span<std::size_t> out) const noexcept;
  std::size_t matchedExpertFrame() const noexcept { return grader_.idtw().bestExpertFrame(); }

 private:
  Grader grader_;
  std::vector<std::vector<JointDirections>> features_;  // per routine
  std::vector<Sensitivity> nu_;
  std::size_t selected_ = 0;
  std::size_t pushed_ = 0;
};

}  // namespace tandem::loop
