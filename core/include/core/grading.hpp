#pragma once
// Grading (SPEC §7, §7.1): voted skeletons in the body frame -> features -> incremental DTW
// against the expert routine -> D_i -> limb scores Z and the session cost.
//
// Two methods (GradingMethod):
//  - Paper: SPEC §7's literal formulas (unit directions, one warping path per joint, open end,
//    D the running mean since the start); kept for comparison on the same recordings;
//  - Product (the default), SPEC §7.1: the pelvis feature and per-feature confidences
//    (features.hpp), a dead zone per feature from the measured noise (feature_noise.hpp), one
//    warping path shared by all joints (idtw.hpp), the session cost closed at the expert's end,
//    and a live score with a forgetting factor for the colours.
//
// What the frame loop calls (Product):
//  - at the start of a session: configure(), setRoutine(expert features, nu, expert confidences,
//    expert noise) with the routine's features from routineFeatures() (or productFeatures()),
//    setUserNoise(measureFeatureNoise(calibration window in the body frame)) after calibration;
//  - per frame: push(voted skeleton in the body frame) (states included: they are the weights);
//  - colours: liveScores()[limb] (NaN = not graded yet: grey, colourForScore does that);
//  - result screen and the stored session: closedLimbScores(), closedJointCosts(),
//    closedSessionCost() once at the end (O(M) with a band).
// jointCosts(), limbScores() and sessionCost() stay the open-end values of eq. 5 and 6.
// \context configure() and setRoutine() at the start of a session (they may allocate);
// push() and the accessors from the frame loop (no allocation).

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "core/body_frame.hpp"
#include "core/feature_noise.hpp"
#include "core/features.hpp"
#include "core/idtw.hpp"
#include "core/limb_scores.hpp"

namespace tandem {

enum class GradingMethod : std::uint8_t { Paper, Product };

// The live score's forgetting: the per-joint cost at the current best match, averaged with
// exponential weights of this time constant (seconds at 30 Hz). Three seconds: long enough that
// one noisy frame does not flash a limb, short enough that a mistake late in a long routine shows
// within a repetition of a typical exercise (bar curl, press: 3-5 s).
inline constexpr float kLiveTimeConstantS = 3.0f;

// The range-of-motion tolerance (Product): people differ in how far they take a movement (SPEC
// §3.2's per-run amplitude; the virtual people draw it from 0.90-1.08), and a coach judges its
// shape. A limb that the expert turns away from the start pose by a chord x (unit directions)
// may differ by kRangeTolerance * x beyond the noise floor without cost: 0.17 rad at the top of a
// 90-degree movement (chord 1.41), an 11 % larger or smaller range. A limb the expert keeps still
// gets no allowance, so a mistake that moves it (a trunk that rocks or inclines, an arm that
// swings, knees that turn out) costs in full; a movement left out (a stiff knee) still costs the
// other 88 % of it.
// The start pose: the confidence-weighted mean of the routine's first kStartPoseFrames.
inline constexpr float kRangeTolerance = 0.12f;
inline constexpr std::size_t kStartPoseFrames = 10;

class Grader {
 public:
  Result<void> configure(std::size_t capacityFrames, std::size_t window,
                         GradingMethod method = GradingMethod::Product);
  // expertWeights: per frame confidences (empty: all 1); expertNoise: measured on the expert's
  // still window (default: typical).
  Result<void> setRoutine(std::span<const JointDirections> expert, const Sensitivity& nu,
                          std::span<const JointWeights> expertWeights = {},
                          const FeatureNoise& expertNoise = typicalFeatureNoise());
  // The user's measured noise (calibration window); typical until called. Takes effect at once
  // (call it before the first push of a session).
  void setUserNoise(const FeatureNoise& user) noexcept;
  const FeatureNoise& userNoise() const noexcept { return userNoise_; }
  void reset() noexcept;

  // One user frame, already in the user's body frame.
  void push(const Skeleton& userInBodyFrame) noexcept;

  const JointCosts& jointCosts() const noexcept { return costs_; }
  const LimbScores& limbScores() const noexcept { return scores_; }
  float sessionCost() const noexcept;
  // Live, with forgetting (Product; the open-end scores under Paper). NaN where not graded yet.
  const LimbScores& liveScores() const noexcept { return live_; }
  const JointCosts& liveCosts() const noexcept { return liveD_; }
  bool graded(std::size_t limb) const noexcept { return !std::isnan(live_[limb]); }
  // Closed at the expert's end (Product; open end under Paper, whose eq. 5 has none).
  JointCosts closedJointCosts() const noexcept;
  LimbScores closedLimbScores() const noexcept;
  float closedSessionCost() const noexcept;

  GradingMethod method() const noexcept { return method_; }
  const IdtwBank& idtw() const noexcept { return bank_; }

 private:
  float costSum(const JointCosts& d) const noexcept;

  GradingMethod method_ = GradingMethod::Product;
  IdtwBank bank_;
  Sensitivity nu_ = defaultSensitivity();
  FeatureNoise userNoise_ = typicalFeatureNoise(), expertNoise_ = typicalFeatureNoise();
  float forget_ = 1.0f;
  JointDirections features_ = zeroJoints();
  JointWeights weights_{};
  std::vector<JointCosts> tolerance_;  // per expert frame (capacity from configure())
  JointCosts costs_{};
  LimbScores scores_{};
  JointCosts liveSum_{}, liveWeight_{}, liveD_{};
  LimbScores live_{};
};

struct GradingOptions {
  std::size_t window = 0;  // 0: full width
  Sensitivity nu = defaultSensitivity();
  GradingMethod method = GradingMethod::Product;
  // Up (minus gravity) in each recording's sensor frame, where an accelerometer gave it.
  std::optional<Vec3> expertUp, userUp;
  bool traceLive = false;  // keep the live scores of every frame (GradeResult::live)
};

// A recording ready to grade against: features, confidences and noise, in its body frame.
struct RoutineFeatures {
  std::vector<JointDirections> features;
  std::vector<JointWeights> weights;
  FeatureNoise noise;
  BodyFrame frame;
};
Result<RoutineFeatures> routineFeatures(std::span<const Skeleton> frames,
                                        GradingMethod method = GradingMethod::Product,
                                        std::optional<Vec3> up = std::nullopt);

// The features of a whole recording from one sensor, in its body frame (SPEC §7 "Body frame").
Result<std::vector<JointDirections>> recordingFeatures(
    std::span<const Skeleton> frames, GradingMethod method = GradingMethod::Product);

struct GradeResult {
  std::size_t frames = 0;
  float sessionCost = 0;      // closed at the expert's end (Product); the paper's open end (Paper)
  JointCosts jointCosts{};    // the same, per joint
  LimbScores limbScores{};    // the same, per limb
  float openSessionCost = 0;  // the open end (eq. 5) at the last frame
  LimbScores liveScores{};    // at the last frame
  std::vector<LimbScores> live;  // per frame, with GradingOptions::traceLive
};

// Grades a whole user recording against an expert recording through the same per-frame path as
// the live system.
Result<GradeResult> gradeRecording(std::span<const Skeleton> expert, std::span<const Skeleton> user,
                                   const GradingOptions& options = {});

}  // namespace tandem
