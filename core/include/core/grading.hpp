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
//  - result screen and the stored session: closedJointCosts() once at the end (a replay of the
//    session, O(N W): kMovedLimbChord), and limbScoresOf() / sessionCostOf() of it.
// jointCosts(), limbScores() and sessionCost() stay the open-end values of eq. 5 and 6.
// \context configure() and setRoutine() at the start of a session (they may allocate);
// push() and the accessors from the frame loop (no allocation).

#include <array>
#include <cstddef>
#include <cstdint>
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
// exponential weights of this time constant (seconds at 30 Hz): one noisy frame does not flash a
// limb, a late mistake shows within a repetition (doc/tuning.md "Grading").
inline constexpr float kLiveTimeConstantS = 3.0f;

// Where the live colours compare each limb: inside an expert's hold the expert's time is
// undetermined for the limb held, and the open end's best match lags the user there. So a limb
// the expert holds at the best match for at least kLiveLookaheadFrames (its run of frames within
// kDeadZoneSigmas * sqrt(2) sigma of the best match's direction, sigma the expert's noise capped
// at the typical one, allowing kHoldOutlierFrames outliers in a row) has as live cost the least
// of its local cost at the best match and at the kLiveLookaheadFrames (0.5 s, about the measured
// lag) expert frames after the hold's end. Only held limbs: a moving limb that looks ahead
// matches the expert's next movement on its way. The session cost keeps the path's own timing.
inline constexpr std::size_t kLiveLookaheadFrames = 15;
inline constexpr std::size_t kHoldOutlierFrames = 2;
inline constexpr std::size_t kLongestHoldFrames = 150;  // 5 s: bounds setRoutine's search

// The range-of-motion tolerance (Product): people differ in how far they take a movement (SPEC
// §3.2's per-run amplitude), and a coach judges its shape. A limb that the expert turns away from
// the start pose by a chord x (unit directions) may differ by kRangeTolerance * x beyond the
// noise floor without cost (an 11 % larger or smaller range); a limb the expert keeps still gets
// no allowance. It shapes the colours only: the session cost that ranks sessions is the same
// closed path's cost without it (closedJointCosts(ranking)), since many real incorrect
// repetitions are a reduced or exaggerated range.
// The start pose: the confidence-weighted mean of the routine's first kStartPoseFrames.
inline constexpr float kRangeTolerance = 0.12f;
inline constexpr std::size_t kStartPoseFrames = 10;

// The closed cost over the movement (Product): a limb that the exercise moves for only part of
// the routine has its mistakes in those frames only, and a mean over every frame dilutes them. So
// a moved limb's closed D is the larger of its mean over the whole closed path and its mean over
// the path's cells where the expert has the limb away from its start pose:
//  - the limb is moved by the exercise: somewhere the expert turns it at least kMovedLimbChord
//    from its start pose (25 degrees: a taught movement, beyond an expert's drift in a hold);
//  - in that expert frame it lies beyond kMovingSigmas * sqrt(2) sigma_expert from the start
//    pose (four dead zones: clearly away, as a moving limb is tracked worse than a still one);
//  - at least kMinMovingShare of the path lies there (a mean over a handful of cells is noise).
// A limb the exercise keeps still is graded over the whole path (a still pose held wrong costs in
// every frame). The measurements behind the constants: doc/tuning.md "Grading".
inline constexpr float kMovedLimbChord = 0.43f;  // 2 sin(12.5 degrees)
inline constexpr float kMovingSigmas = 4.0f * kDeadZoneSigmas;
inline constexpr float kMinMovingShare = 0.05f;

// In the session cost (the ranking, not the colours), a limb the exercise keeps still counts
// less than its closed cost: on real people that cost is mostly their own standing pose and
// tracking bias rather than how they exercise. Most of all in the pelvis and legs, which the
// sensor tracks worst and whose stance differs most between people (KIMORE's legs in the arm and
// trunk exercises: D about 1.2, ordering people against the clinicians' scores the wrong way):
// they count kStillLegRankWeight. A still limb of the upper body is more often held in a taught
// pose (UI-PRMD's side lunge: the arms' errors separate its takes) and counts
// kStillLimbRankWeight. A still limb held wrong still costs, and is still coloured by its full
// cost.
// Compensation by the body's axis (the ranking only): a person who cannot do a movement leans or
// twists the trunk to make up for it. The stance does not carry that; how far the trunk sways
// during the exercise does. So for each feature of the axis (lower spine, upper spine, neck) that
// the exercise keeps still, the session's sway is the median over its seen frames of the chord
// from the person's own start pose (the confidence-weighted mean of the first kStartPoseFrames,
// SPEC §9), and the ranking adds kAxisSwayWeight times how far it exceeds the expert's own sway
// measured the same way. Both chosen on UI-PRMD's and KIMORE's odd subjects, reported on the
// even ones (doc/tuning.md "Grading").
inline constexpr float kStillLimbRankWeight = 0.4f;
inline constexpr float kStillLegRankWeight = 0.1f;
inline constexpr float kAxisSwayWeight = 1.0f;
// In the ranking, a still limb counts only the frames where the sensor reported both of its ends
// Tracked: its ranking cost is scaled by that share of the session. A still limb's cost is mostly
// the person's stance and the tracker's bias, and where the SDK infers a joint it cannot see (a
// leg reported Inferred: KIMORE's badly tracked still legs) only the bias is left, deciding a
// person's rank. A moved limb's inferred frames still carry the movement and count by their
// confidence as before. The SDK's state only, not the length check (features.hpp): counting only
// frames of full confidence cost UI-PRMD's held-out subjects (doc/tuning.md "Grading").
inline constexpr std::array<std::size_t, 3> kAxisFeatures = {
    index(Joint::Spine), index(Joint::ShoulderCenter), index(Joint::Head)};

class Grader {
 public:
  // userCapacityFrames: the longest session graded over the movement (0: twice capacityFrames);
  // a longer one is graded over the whole path only.
  Result<void> configure(std::size_t capacityFrames, std::size_t window,
                         GradingMethod method = GradingMethod::Product,
                         std::size_t userCapacityFrames = 0);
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
  // Closed at the expert's end (Product; open end under Paper, whose eq. 5 has none), with the
  // cost over the movement (kMovedLimbChord). O(N W) (a replay of the session's columns): call
  // it once, at the end, and derive the scores and the session cost from it.
  // ranking (optional): the same closed costs without the range-of-motion tolerance, for the
  // session cost that ranks sessions and feeds the trend (kRangeTolerance), a limb the exercise
  // keeps still counted kStillLimbRankWeight (kStillLegRankWeight for the pelvis and legs), plus
  // the axis's sway (kAxisSwayWeight).
  JointCosts closedJointCosts(JointCosts* ranking = nullptr) const noexcept;
  LimbScores limbScoresOf(const JointCosts& d) const noexcept;
  float sessionCostOf(const JointCosts& d) const noexcept { return costSum(d); }
  LimbScores closedLimbScores() const noexcept { return limbScoresOf(closedJointCosts()); }
  float closedSessionCost() const noexcept {
    JointCosts ranking{};
    (void)closedJointCosts(&ranking);
    return costSum(ranking);
  }

  GradingMethod method() const noexcept { return method_; }
  const IdtwBank& idtw() const noexcept { return bank_; }

 private:
  float costSum(const JointCosts& d) const noexcept;
  void findMovement(std::span<const JointDirections> expert, std::span<const JointWeights> weights,
                    const JointDirections& start, const FeatureNoise& noise) noexcept;
  void findHolds(std::span<const JointDirections> expert, std::span<const JointWeights> weights,
                 const FeatureNoise& noise) noexcept;
  JointCosts liveLocalCosts() const noexcept;
  // findMovement(): the expert has this joint's limb away from its start pose somewhere.
  bool movedByTheExercise(std::size_t joint) const noexcept;
  // kAxisSwayWeight: the ranking's added cost per joint, from the session's kept axis features.
  JointCosts axisSwayCosts() const noexcept;

  GradingMethod method_ = GradingMethod::Product;
  IdtwBank bank_;
  Sensitivity nu_ = defaultSensitivity();
  FeatureNoise userNoise_ = typicalFeatureNoise(), expertNoise_ = typicalFeatureNoise();
  float forget_ = 1.0f;
  JointDirections features_ = zeroJoints();
  JointWeights weights_{};
  std::vector<JointCosts> tolerance_;  // per expert frame (capacity from configure())
  // Per expert frame and joint: 1 where the expert has a moved limb away from its start pose.
  std::vector<JointCosts> moving_;
  // Per expert frame and joint: how many frames that joint's feature stays held after it.
  std::vector<std::array<std::uint16_t, kJointCount>> holdLength_;
  // The axis sway (kAxisSwayWeight): the expert's, and the session's features and confidences
  // (fixed storage from configure(), the session's first userCapacityFrames) with the scratch
  // that setRoutine() and closedJointCosts() sort in.
  JointCosts expertSway_{};
  std::array<std::vector<Vec3>, kAxisFeatures.size()> userAxis_;
  std::array<std::vector<float>, kAxisFeatures.size()> userAxisWeight_;
  std::size_t userAxisFrames_ = 0;
  mutable std::vector<float> swayScratch_;
  JointCosts costs_{};
  LimbScores scores_{};
  JointCosts liveSum_{}, liveWeight_{}, liveD_{};
  // Per joint: the session's frames whose feature's two ends the sensor reported Tracked.
  JointCosts reportedTracked_{};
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
  JointCosts rankingCosts{};  // the session cost's terms per joint (they sum to sessionCost)
  LimbScores limbScores{};    // the same, per limb
  float openSessionCost = 0;  // the open end (eq. 5) at the last frame
  LimbScores liveScores{};    // at the last frame
  std::vector<LimbScores> live;  // per frame, with GradingOptions::traceLive
  std::size_t take = 0;          // gradeAgainstTakes(): the nearest take
};

// Grades a whole user recording against an expert recording through the same per-frame path as
// the live system.
Result<GradeResult> gradeRecording(std::span<const Skeleton> expert, std::span<const Skeleton> user,
                                   const GradingOptions& options = {});

// Against several takes of the expert: one recording is a noisy template (an expert's own
// repetitions differ in range and timing as much as a correct user's do), so the user is graded
// against each take. The session cost (and its terms) is the mean over the takes: the expected
// cost against the expert's way of doing it, where the nearest take rewards a chance match with
// one demonstration (doc/tuning.md "Several takes of the expert"). The rest (joint costs, limb
// scores, the live trace) are the nearest take's, the one with the lowest session cost (ties:
// the first): the demonstration the person is shown against.
// The rule, written once: each take's closed result goes in, in the routine's order, and add()
// says whether it is the nearest so far (whose joint costs and scores the caller keeps).
// gradeAgainstTakes() and the loop's grading stage both combine their takes through it. No
// allocation.
class TakeCombiner {
 public:
  bool add(float sessionCost, const JointCosts& rankingCosts) noexcept;
  std::size_t takes() const noexcept { return takes_; }
  std::size_t nearest() const noexcept { return nearest_; }  // from 0; 0 before any take
  float sessionCost() const noexcept;                         // the mean over the takes
  JointCosts rankingCosts() const noexcept;                   // the mean per joint

 private:
  std::size_t takes_ = 0, nearest_ = 0;
  float nearestCost_ = 0, costSum_ = 0;
  JointCosts rankingSum_{};
};

// Every take through gradeRecording(), combined by TakeCombiner; at least one take.
Result<GradeResult> gradeAgainstTakes(std::span<const std::vector<Skeleton>> takes,
                                      std::span<const Skeleton> user,
                                      const GradingOptions& options = {});

}  // namespace tandem
