#pragma once
// Incremental open-end dynamic time warping (SPEC §7; paper eq. 5).
//
// User frames a = 1..N arrive one at a time; the expert routine has frames b = 1..M. With the
// local cost c_i(a,b) of joint i, the accumulated cost is
//   G(a,b) = c(a,b) + min(G(a-1,b), G(a-1,b-1), G(a,b-1)),
// the path starting at (1,1), covering every user frame and ending at any expert frame:
//   D_i = min over b of G(N,b) / N.
// Two kinds of warping path (WarpPath):
//  - PerJoint, the paper's: every joint warps on its own, c_i(a,b) = ||J_i(U_a) - J_i(E_b)||;
//  - Shared, the product's (SPEC §7.1): one path for the whole body, chosen on the summed cost
//    sum_i c_i, and every joint's cost accumulated along that one path. A person follows one
//    timing; a joint-by-joint path lets each limb pick its own timing, hides a limb that is out
//    of step, and makes the band (which can only follow one timing) grade differently from the
//    full width. With one path the band equals the full width whenever that path stays inside.
//    Here the local cost is weighted and has a dead zone (noise floor) per joint:
//      c_i(a,b) = w_i(a) w_i(b) max(0, ||J_i(U_a) - J_i(E_b)|| - tau_i(b)),
//    w the tracking confidence of the user's and the expert's frame, tau_i(b) the noise floor
//    plus expert frame b's tolerance, and D_i divides by the
//    user's summed confidence sum_a w_i(a) instead of N.
// Each push() updates one column of G in place: O(M) per joint at full width, O(W) with a band of
// W expert frames around the current best match (in the spirit of Dixon's on-line time warping).
// The band is shared by all joints and placed around the expert frame where the (summed) column
// is lowest: a quarter of it behind that frame, three quarters ahead, since the open end's best
// match lags the user in an expert's hold and then jumps (doc/tuning.md "Grading").
//
// The session cost may also be closed at the expert's end (closedCosts()): G(N, M) / N, the path
// finished by horizontal steps from the band's end when the band has not reached it, so that a
// person who stops half way or stands still pays for the part of the routine never performed.
//
// Over the movement (closedMovementCosts(), Shared mode): along the same closed path, each joint's
// mean cost over the cells where a given mask says the expert moves that limb. The bank keeps
// every pushed user frame and its band (fixed storage from configure()) and replays the columns
// once at the end: the same local costs and the same choices of predecessor as push(), so the
// path is the one closedCosts() ends, and three sums are carried along it per joint. The replay
// costs O(N W) once per session (N user frames; W the band, M at full width).
//
// The 19 graded joints are lanes of one vector (lane l grades joint l+1; the last lane pads in
// PerJoint mode and holds the summed cost in Shared mode), so the column update vectorises
// across joints on SSE and NEON alike.
//
// Budget (SPEC §11): 20 joints, M = 5,400, full width, with voting and limb scores: well under
// 100 us per frame; window 121: under 20 us. See tests/bench/pipeline_bench.cpp.
// \context configure() and setExpert() may allocate (start of a session); reset(), push() and the
// accessors never allocate and are called from the frame loop only.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/features.hpp"
#include "core/result.hpp"

namespace tandem {

using JointCosts = std::array<float, kJointCount>;  // D_i; [0], the root, is 0

enum class WarpPath : std::uint8_t { PerJoint, Shared };

class IdtwBank {
 public:
  static constexpr std::size_t kLanes = kJointCount;  // 19 graded joints + 1 pad / total

  // capacityFrames: the longest routine this bank will hold. window: 0 for the full width, else
  // the band width W in expert frames. userCapacityFrames (Shared mode): the longest session
  // kept for closedMovementCosts() (0: twice capacityFrames); a longer one is graded without it.
  Result<void> configure(std::size_t capacityFrames, std::size_t window,
                         WarpPath path = WarpPath::PerJoint, std::size_t userCapacityFrames = 0);
  // Copies the expert's features (and per-frame confidences, default 1) into the fixed storage
  // and resets. tolerance (Shared mode; default 0): per expert frame and joint, an allowance
  // added to that frame's dead zone (the grader's range-of-motion tolerance, grading.hpp).
  Result<void> setExpert(std::span<const JointDirections> expert,
                         std::span<const JointWeights> weights = {},
                         std::span<const JointCosts> tolerance = {});
  // The dead zone tau_i per joint (Shared mode; 0 by default); each expert frame's dead zone is
  // tau_i plus its tolerance.
  void setDeadZone(const JointCosts& tau) noexcept;

  void reset() noexcept;
  // weights: the user frame's confidence per joint (Shared mode; null: 1 everywhere).
  void push(const JointDirections& user, const JointWeights* weights = nullptr) noexcept;

  // Open end: D_i at the best match of the latest frame.
  JointCosts costs() const noexcept;
  // Closed at the expert's end: D_i of the path ending at (N, M). O(M) when the band has not
  // reached the end: call it at the end of a session, not every frame.
  JointCosts closedCosts() const noexcept;
  // Along the closed path, per joint: the mean local cost over the path's cells (a, b) where
  // moving[b][joint] is 1, as a cost per user frame like closedCosts() (the mean per cell times
  // the path's cells per user frame; it equals closedCosts() where moving is 1 everywhere).
  // share[joint]: those cells' share of the path (weighted by the user's confidence). Both 0
  // where no such cell lies on the path, and everywhere when the session outgrew the stored
  // frames (then false is returned). moving: a row per expert frame (0 or 1 per joint), at
  // least expertFrames() rows.
  // bare (optional): the same closed path's costs with the noise floor alone as the dead zone (no
  // tolerance), over the whole path and over the moving cells.
  // Shared mode; O(N W): once, at the end of a session.
  struct BareCosts {
    JointCosts whole{}, overMovement{};
  };
  bool closedMovementCosts(std::span<const JointCosts> moving, JointCosts& costs,
                           JointCosts& share, BareCosts* bare = nullptr) const noexcept;
  // The local cost c_i(N, b) of the latest user frame against expert frame b.
  JointCosts localCosts(std::size_t expertFrame) const noexcept;
  // One joint's: localCosts(expertFrame)[joint], the same value, without the other lanes.
  float localJointCost(std::size_t expertFrame, std::size_t joint) const noexcept;
  // The user's summed confidence per joint (N per joint in PerJoint mode).
  const JointWeights& userWeight() const noexcept { return userWeight_; }

  std::size_t userFrames() const noexcept { return userFrames_; }
  std::size_t expertFrames() const noexcept { return expertFrames_; }
  std::size_t window() const noexcept { return window_; }
  WarpPath path() const noexcept { return path_; }
  // The expert frame that best matches the user's latest frame (lowest summed accumulated cost):
  // where the user is in the routine. 0 before the first push.
  std::size_t bestExpertFrame() const noexcept;
  // First and last expert frames of the band used for the latest frame.
  std::size_t bandBegin() const noexcept { return bandLo_; }
  std::size_t bandEnd() const noexcept { return bandHi_; }

 private:
  std::size_t argminOfSummedColumn(std::size_t lo, std::size_t hi) const noexcept;
  // c_l(N, b) for every lane: Shared mode's weighted costs with the summed lane, else distances.
  void localCostsAt(std::size_t expertFrame, float* c) const noexcept;
  void applyDeadZone() noexcept;
  JointCosts normalised(const float* g) const noexcept;

  WarpPath path_ = WarpPath::PerJoint;
  std::size_t capacity_ = 0;
  std::size_t window_ = 0;
  std::size_t expertFrames_ = 0;
  std::size_t userFrames_ = 0;
  std::size_t bandLo_ = 0, bandHi_ = 0;
  std::size_t centre_ = 0;
  std::size_t best_ = 0;
  std::vector<float> expert_;     // [b][x|y|z|w|dead zone][lane]
  std::vector<float> tolerance_;  // [b][lane]
  std::vector<float> column_;     // G(a, b) for the latest a: [b][lane]
  // closedMovementCosts(): every pushed user frame ([a][x|y|z|w][lane]) and its band's first
  // expert frame, and the replay's column ([b][G total | moving cost | moving weight | weight]),
  // scratch that the const replay overwrites (the bank belongs to one thread, the frame loop).
  std::size_t userCapacity_ = 0;
  std::vector<float> pushedFrames_;
  std::vector<std::uint32_t> bandLoOf_;
  mutable std::vector<float> replay_;
  std::array<float, kLanes> columnMin_{};
  std::array<float, kLanes> tau_{};
  // The latest user frame (for the closed end and the local costs).
  std::array<float, kLanes> ux_{}, uy_{}, uz_{}, uw_{};
  JointWeights userWeight_{};
};

}  // namespace tandem
