#pragma once
// Voting (SPEC §6; paper II-A eqs. 1-4): one fused skeleton from S >= 1 sensors, each already
// transformed into the main sensor's frame.
//  1. d_si = min over joints k of the same skeleton, k != i and not connected to i, of
//     ||P_si - P_sk||^2 (a joint close to another body part is likely self-occluded);
//  2. wbar_si = d_si / sum_t d_ti (1/S when the sum is 0);
//  3. h_si = theta (Tracked), 1 - theta (Inferred), 0 (NotTracked);
//  4. w_si = (wbar_si h_si)^4 / sum_t (wbar_ti h_ti)^4; a joint with all weights 0 keeps its last
//     voted direction from its parent (at the calibrated length: the limb stays whole when the
//     parent moves) and is reported Inferred;
//  5. per joint, root outwards, the parent already voted: minimise sum_s w_si ||P_Vi - P_si||^2
//     subject to ||P_Vi - P_Vparent|| = l_i.
// Step 5 is solved either by the paper's SQP (Newton steps on the Lagrangian, started at the
// reported position of the highest-weight sensor, stopping when the joint moves less than
// 0.1 mm or after 50 iterations) or by its closed form: with sum_s w_si = 1 the objective is
// ||P_Vi - m||^2 + const for the weighted mean m, so the minimum on the sphere is the projection
// of m onto it. The two agree (tests); the closed form is the fast path. The SQP's answer is
// checked (finite, on the sphere, and a minimum: the Lagrangian's Hessian 2 (W + lambda) I
// positive on the tangent plane) and replaced by the closed form when it fails (counted).
//
// Step 1's distance is clamped (the product's departure, SPEC §7.1's spirit): at most
// kOcclusionClearM squared (beyond it a joint is clear of the body and more distance says
// nothing more), and an Inferred report's at most the smallest of the Tracked reports' of the
// same joint. Otherwise a far Inferred joint (the SDK's guess, often far from any body part)
// gets a d hundreds of times a Tracked one's near the body, and outweighs theta's factor of 9
// after the fourth power.
//
// A joint that no sensor reports Tracked (the product's departure again): only the best-founded
// guesses vote, those of the sensors that report the most of the joint's neighbours (its parent
// and children) Tracked, by eq. 1-4 among themselves. A guess between seen joints is held by
// them; one whose neighbours are guesses too is a guess on a guess (the side sensor's swinging
// arm behind the body), and eq. 1's d says nothing about which of two guesses is nearer the truth.
//
// Budget (SPEC §11): 2 sensors, 20 joints, a few hundred nanoseconds per frame.
// \context configure() at start; vote() from the frame loop (no allocation, no exceptions).

#include <array>
#include <cstddef>
#include <span>

#include "core/calibration.hpp"
#include "core/skeleton.hpp"

namespace tandem {

enum class VotingSolve { ClosedForm, Sqp };
enum class SqpStart { HighestWeightSensor, PreviousVote };

struct VotingOptions {
  float theta = 0.9f;  // in (0.5, 1)
  VotingSolve solve = VotingSolve::ClosedForm;
  SqpStart sqpStart = SqpStart::HighestWeightSensor;  // the paper's start
  float sqpToleranceM = 1e-4f;                        // 0.1 mm
  int sqpMaxIterations = 50;
  bool sqpFallback = true;  // replace an SQP answer that is not a minimum by the closed form
};

// Beyond this distance from every other (non-connected) joint, a joint is clear of the body.
inline constexpr float kOcclusionClearM = 0.30f;

// Solution of one per-joint problem.
struct SphereSolution {
  Vec3 position;
  int iterations = 0;
  double lambda = 0;  // the Lagrange multiplier at the end
};

// True when x (with multiplier lambda) is a constrained minimum: finite, on the sphere (within
// 1 mm or 1 %), stationary, and the Hessian of the Lagrangian positive on the tangent plane.
bool isSphereMinimum(const SphereSolution& s, std::span<const Vec3> reported,
                     std::span<const float> weights, const Vec3& centre, float radius) noexcept;

// min ||x - m||^2 subject to ||x - centre|| = radius: the projection of m onto the sphere.
Vec3 closestOnSphere(const Vec3& m, const Vec3& centre, float radius,
                     const Vec3& fallbackDir) noexcept;

// The paper's SQP for min sum_s w_s ||x - p_s||^2 subject to ||x - centre||^2 = radius^2, from
// `start`: Newton steps on the KKT system of L = f + lambda (||x - c||^2 - r^2).
SphereSolution sqpOnSphere(std::span<const Vec3> reported, std::span<const float> weights,
                           const Vec3& centre, float radius, const Vec3& start, float tolerance,
                           int maxIterations) noexcept;

class VotingSolver {
 public:
  void configure(std::size_t sensorCount, const LimbLengths& limbLengths,
                 const VotingOptions& options = {});

  // perSensor: S skeletons in the main frame. Returns the voted skeleton (valid until the next
  // call).
  const Skeleton& vote(std::span<const Skeleton> perSensor) noexcept;

  // The weights w_si of the last vote: [sensor][joint].
  float weight(std::size_t sensor, std::size_t joint) const noexcept { return w_[sensor][joint]; }
  // Iterations the SQP took for a joint in the last vote (0 with the closed form).
  int iterations(std::size_t joint) const noexcept { return iterations_[joint]; }
  // SQP answers replaced by the closed form since configure().
  std::size_t sqpFallbacks() const noexcept { return sqpFallbacks_; }

 private:
  void computeWeights(std::span<const Skeleton> perSensor) noexcept;

  std::size_t sensorCount_ = 1;
  LimbLengths lengths_{};
  VotingOptions options_;
  std::array<std::array<float, kJointCount>, kMaxSensors> w_{};
  std::array<int, kJointCount> iterations_{};
  Skeleton voted_;
  bool hasPrevious_ = false;
  std::size_t sqpFallbacks_ = 0;
};

// How well one sensor's guess of a joint it does not see is founded: the joint's neighbours
// (parent, children) that sensor reports Tracked.
int guessFoundation(const Skeleton& s, std::size_t joint) noexcept;

// Step 1 for one skeleton: the self-occlusion distance d_i of every joint (NotTracked joints are
// not reported positions and are left out as neighbours).
void selfOcclusionDistances(const Skeleton& s, std::array<float, kJointCount>& d) noexcept;

}  // namespace tandem
