#pragma once
// Repetitions (SPEC §8, §7.2): the expert's movement cycles found in the routine's recording, and
// a user's counted against them, with the range of motion of each counted repetition.
//
// A pose is its limb directions (features.hpp, the product's: the pelvis for the hips; the hands
// and feet left out, 8 cm limbs that jitter by tens of degrees). An excursion is a stretch where
// the pose leaves the start pose (the component-wise median of the first kRepStartPoseFrames)
// and comes back.
//  - The expert (at load): the distance from the start pose over all limbs as one vector (its
//    running median over kSignalMedianFrames); an excursion rises beyond kExpertPeakShare of the
//    recording's largest distance and ends below kExpertReturnShare of it. One repetition is the
//    shortest run of excursions that repeats: marching's left and right lifts, or brush knee's
//    two mirrored sides, make one repetition of two excursions, since their mean displacements
//    over their far parts differ by more than kSamePeakShare of their lengths. A recording whose
//    excursions do not repeat is one repetition. Each excursion of the repetition gives an axis:
//    its mean displacement over the far part, averaged over the repetitions, scaled so that the
//    expert's furthest frame along it is 1.
//  - The limbs the exercise works: those whose largest displacement along an axis (either side)
//    is at least kWorkedLimbShare of the largest limb's, each weighted by that share. The reach
//    is the distance from the start pose over them (a person who sways, holds their arms
//    differently, or does the movement in their own way moves the other limbs, or moves these
//    in another direction), over the expert's largest; 1 at the expert's furthest.
//  - The user (per frame): the reach, and the progress along each axis and along its mirror
//    (the other side of the body), the projection of the pose minus the user's own start pose,
//    each signal its running median. An excursion starts once the reach has risen
//    kCountedProgress above its valley (the start pose before the first excursion, then the
//    lowest reach since the last one ended) and the progress along one axis passes
//    kAxisProgress (a horse stance's step aside moves the legs as far as its sinking does, but
//    not along the axis), or kHalfShare of the median of the person's own last excursions'
//    progress along their axes where that is less (a person whose range along the axis falls
//    short of the expert's still repeats, and a half repetition is one by their own), and ends when the reach is back below kExpertReturnShare, or, where
//    that finds the expert's own repetitions with none of its excursions a half one
//    (RepetitionModel::backAlongAxis), when the reach has fallen back to kBackShare of its rise
//    above the valley: a person who rests a little away from where they started, and further
//    away as the repetitions go on. Its phase is the axis it went furthest along (the mirrored one only beyond
//    kMirrorFactor times further), or the phase the repetition under way expects next where it
//    went nearly as far along that one (kPhaseTieShare). An excursion whose reach is short of
//    kHalfShare of the median of the person's last kTypicalExcursions is a half repetition: not
//    counted. One back
//    sooner than kBriefExcursionShare of the expert's excursions (their median frames from
//    arming to back, RepetitionModel::excursionFrames) is neither: a foot lifted to step aside,
//    a moment's motion of the tracker's limbs. A
//    repetition counts once its excursions have been done in their order (from any of them).
//    Jitter and pauses at the top or the bottom count nothing (hysteresis and medians).
//  - A recording that starts partway through a repetition: before the first excursion, a pose
//    further back than the start pose along every axis (by kRestBeyondShare) is the rest; it
//    becomes the start pose, and what was done before it counts as an excursion if its
//    furthest pose along the axes reaches kCountedProgress from the rest.
//    Constants chosen on UI-PRMD subjects 1-2 among those that count every virtual performance
//    exactly (doc/tuning.md "Repetitions").
//  - Range of motion (range_of_motion.hpp): per counted repetition, each angle's range over the
//    frames since the previous repetition was counted (so the rest before it is included); the
//    target is the same measured on the expert's own recording, mean over its repetitions. The
//    angles the exercise works are those whose target is at least kWorkedRangeDeg.
// \context findRepetitions() at the start of a session (allocates); RepetitionCounter::push()
// per frame (allocates nothing, never throws).

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include "core/body_frame.hpp"
#include "core/features.hpp"
#include "core/own_repetitions.hpp"
#include "core/range_of_motion.hpp"
#include "core/result.hpp"

namespace tandem {

inline constexpr std::size_t kRepStartPoseFrames = 10;
inline constexpr float kExpertPeakShare = 0.5f;
inline constexpr float kExpertReturnShare = 0.3f;
inline constexpr float kSamePeakShare = 0.5f;
inline constexpr float kCountedProgress = 0.4f;
inline constexpr float kBackShare = 0.4f;
inline constexpr float kHalfShare = 0.6f;
inline constexpr float kWorkedRangeDeg = 20.0f;
inline constexpr float kMirrorFactor = 1.5f;
inline constexpr float kAxisProgress = 0.4f;
inline constexpr float kWorkedLimbShare = 0.5f;
inline constexpr float kRestBeyondShare = 0.2f;
// The person's own period is at least this share of the expert's repetition: a person does not
// repeat the exercise twice as fast as the expert, and the body tracker's limbs moving through a
// held pose repeat far faster (doc/tuning.md "Repetitions"; chosen on UI-PRMD subjects 1-2).
inline constexpr float kOwnPeriodShare = 0.5f;
// An excursion back sooner than this share of the expert's (RepetitionModel::excursionFrames)
// is no repetition, nor half of one: a foot lifted to step aside, a moment's motion of the
// tracker's limbs (doc/tuning.md "Repetitions"; chosen on virtual people 2-3 from depth and
// UI-PRMD subjects 1-2).
inline constexpr float kBriefExcursionShare = 0.2f;
// An excursion that went along the phase the repetition under way expects next at least
// 1 - kPhaseTieShare as far as along the phase it went furthest along is the expected one: the
// order of the expert's phases decides where the axes cannot (doc/tuning.md "Repetitions"; chosen
// on virtual people 2-3 from depth, UI-PRMD and the skeletons unchanged from 0 to 0.5).
inline constexpr float kPhaseTieShare = 0.3f;
// A repetition the person's own motion counted is ranged over this many of its periods from
// where it matched: a whole period holds each extreme of a periodic motion whatever its phase,
// and the rest guards against a period found a little short of the person's cycle.
inline constexpr float kOwnRangePeriods = 1.25f;
// The distance and progress signals are each the running median of this many frames (a sixth
// of a second): a single mistracked frame is neither a peak nor a return.
inline constexpr std::size_t kSignalMedianFrames = 5;
inline constexpr std::size_t kTypicalExcursions = 5;
// Excursions per repetition and repetitions in an expert recording that are told apart.
inline constexpr std::size_t kMaxRepetitionPhases = 8;

struct RepetitionRange {
  std::size_t first = 0, last = 0;  // frames, inclusive
  MotionAngles range{};             // degrees, per angle
};

struct RepetitionModel {
  std::size_t phases = 0;  // excursions per repetition
  std::array<JointDirections, kMaxRepetitionPhases> axis{};
  std::array<JointDirections, kMaxRepetitionPhases> mirroredAxis{};  // the other side's
  std::array<float, kMaxRepetitionPhases> axisPeak{};  // the expert's farthest projection
  // Back from an excursion also where the progress has fallen to kBackShare of its peak: true
  // where that finds the expert's own repetitions (not for excursions of several poses, whose
  // progress along the one axis dips between them).
  bool backAlongAxis = true;
  float returnDistance = 0;  // back at the start pose: kExpertReturnShare of the largest distance
  // The weight of each limb in the reach (its share of the expert's movement, either side) and
  // the expert's largest worked distance: a user's reach is their worked distance over it.
  JointWeights limbWeight{};
  float reachPeak = 0;
  // The median frames of the expert's excursions, from arming to back, as the counter found them
  // (0 where the recording is one repetition: no excursion is then too brief).
  std::size_t excursionFrames = 0;
  std::vector<RepetitionRange> expert;  // the expert's repetitions
  MotionAngles target{};                // mean range per repetition over the expert's
  std::array<bool, kMotionAngleCount> worked{};
  std::size_t mainAngle = 0;  // the worked angle of the largest target

  std::size_t repetitions() const noexcept { return expert.size(); }
  // The shortest period the person's own motion may repeat with (frames): kOwnPeriodShare of
  // the expert's median repetition.
  std::size_t shortestOwnPeriod() const noexcept;
};

// The start pose of a recording in the body frame: the mean direction per limb of its first
// frames.
JointDirections startPose(std::span<const JointDirections> features) noexcept;

// Features of a recording already in its body frame.
std::vector<JointDirections> poseFeatures(std::span<const Skeleton> inBodyFrame);

// The body frame of a repetition recording: from its start pose (the joint-wise median of the
// first kRepStartPoseFrames), where the person stands before the movement; the stillest second
// of a short repetition can be its bottom.
Result<BodyFrame> startBodyFrame(std::span<const Skeleton> frames);

// The expert's repetitions, their axes and targets, from the routine's frames (body frame).
Result<RepetitionModel> findRepetitions(std::span<const Skeleton> expertInBodyFrame);

// The count at a session's end (RepetitionCounter::finish()): the expert's count, or, where the
// person went as far as kCountedProgress of the expert's furthest in their own way, the
// person's own where their motion repeats and the expert's agrees with neither of its counts and
// is below them (the expert's count misses, it rarely adds), and at least one.
// underWay: the session runs on (a live tally, with own from OwnMotion::repeats(true)): no
// floor of one, as the person may be on their way out.
std::size_t reconciledCount(const RepetitionModel& model, std::size_t expertCount,
                            const OwnRepeats& own, bool underWay = false) noexcept;

// The live count is tallied this often (once a second): the count the session would end with
// were it to end then (reconciledCount() on the frames so far, of the person's own periods only
// the whole ones: OwnMotion::repeats(underWay)), which the shown count never falls below and
// the final count never falls below either.
inline constexpr std::size_t kLiveTallyFrames = 30;

// A whole recording's repetitions (its body frame from its start, startBodyFrame()), tallied
// every kLiveTallyFrames as the box does while the session runs.
struct RecordingRepetitions {
  std::size_t count = 0;
  std::vector<std::size_t> live;  // per frame, the count shown then (finish() not yet)
  std::size_t expertCount = 0;    // what the expert's excursions alone counted
  std::size_t halves = 0;         // excursions left as half repetitions
  OwnRepeats own;                 // the person's own motion at the end
  std::vector<RepetitionRange> repetitions;
  MotionAngles meanRange{};
};
Result<RepetitionModel> expertRepetitions(std::span<const Skeleton> expertRecording);
Result<RecordingRepetitions> countRepetitions(const RepetitionModel& model,
                                              std::span<const Skeleton> userRecording);

// Counts a user's repetitions live.
class RepetitionCounter {
 public:
  // Keeps the ranges of up to maxRecorded repetitions (more are counted, not kept), and the
  // person's own motion over up to ownFrames frames (0: the count is the expert's alone).
  void configure(const RepetitionModel& model, std::size_t maxRecorded,
                 std::size_t ownFrames = kOwnMotionFrames);
  void reset() noexcept;
  // One user frame in the user's body frame.
  void push(const Skeleton& userInBodyFrame) noexcept;
  // The session's end: an excursion that has passed kCountedProgress and come back below it
  // (on its way back to the start pose when the recording stops) counts.
  // countUnderWay: any excursion under way counts (the expert's recording, whole by definition).
  // Then, where the person's own motion repeats more often than the expert's excursions were
  // counted (own_repetitions.hpp), the count is their own: reconciledCount(), and never below
  // what settle() made sure of; the repetitions and their ranges are then the person's own
  // whole ones (OwnMotion::wholeStarts(), kOwnRangePeriods each), not the few excursions the
  // expert's count closed. True when it closed one.
  bool finish(bool countUnderWay = false) noexcept;
  // A count made sure while the session runs (a live tally, reconciledCount() on the frames so
  // far): count() is never below it from now on, nor is the count finish() gives.
  void settle(std::size_t sure) noexcept { sure_ = sure > sure_ ? sure : sure_; }

  // The count so far: the expert's excursions counted, or what settle() made sure of if more.
  std::size_t count() const noexcept { return count_ > sure_ ? count_ : sure_; }
  // The excursions counted against the expert's alone (before finish(); after it, the count).
  std::size_t expertCount() const noexcept { return count_; }
  // What the expert's excursions alone counted at the session's end, before reconciledCount().
  std::size_t expertCountAtEnd() const noexcept { return expertAtEnd_; }
  // What the person's own motion repeats, as finish() read it (nothing before).
  const OwnRepeats& ownRepeats() const noexcept { return ownRepeats_; }
  // The last frame's pose as the person's own motion reads it (the counted limbs; the others
  // zero): what a live tally is fed.
  const JointDirections& ownPose() const noexcept { return ownPose_; }
  // Frames pushed since configure() or reset().
  std::size_t frames() const noexcept { return frame_; }
  // Excursions left uncounted as half repetitions.
  std::size_t halves() const noexcept { return halves_; }
  // The median frames of the last kTypicalExcursions excursions counted, from arming to back.
  std::size_t typicalExcursionFrames() const noexcept;
  std::span<const RepetitionRange> repetitions() const noexcept {
    return {recorded_.data(), recorded_.size()};
  }
  // The mean range per angle over the counted repetitions (0 where none was counted).
  MotionAngles meanRange() const noexcept;
  // Progress of the excursion under way (0 at the start pose, 1 at the expert's peak).
  float progress() const noexcept { return progress_; }

 private:
  bool closeExcursion() noexcept;  // true when it completes a repetition
  bool closeAtEnd(bool countUnderWay) noexcept;  // true when it closes one
  bool closeUnderWayAtStart() noexcept;  // true when it closes one
  bool excursionDone(std::size_t phase, bool mirror) noexcept;  // true when it completes a repetition
  void rangeOwnRepetitions() noexcept;  // the ranges of the person's own whole repetitions

  const RepetitionModel* model_ = nullptr;
  std::vector<RepetitionRange> recorded_;  // capacity from configure()
  JointDirections start_{}, last_{};
  JointWeights weights_{};
  std::size_t sure_ = 0;
  JointDirections ownPose_{};
  std::size_t frame_ = 0, count_ = 0, phasesDone_ = 0, nextPhase_ = 0, repFirst_ = 0, halves_ = 0;
  bool away_ = false;  // in an excursion that has passed kCountedProgress
  bool mirror_ = false;  // the repetition under way is the expert's mirrored
  // Per axis (then per mirrored axis), the excursion's largest progress.
  std::array<float, 2 * kMaxRepetitionPhases> peak_{};
  float progress_ = 0, peakReach_ = 0;
  // The lowest reach since the last excursion closed, and the one the excursion under way rose
  // from: back is measured from it.
  float valley_ = 0, base_ = 0;
  // Before the first excursion: the furthest progress along the axes and its pose, and whether
  // the start pose has since moved back to the person's rest (closeUnderWayAtStart()).
  float farthestBefore_ = 0;
  JointDirections farPose_{};
  bool anchored_ = false;
  MotionAngles smoothed_{};
  AngleSmoother smoother_;
  std::array<JointDirections, kRepStartPoseFrames> first_{};
  using Signals = std::array<float, 2 * kMaxRepetitionPhases + 1>;
  std::array<Signals, kSignalMedianFrames> signals_{};
  std::size_t signalFilled_ = 0, signalNext_ = 0;
  std::array<float, kTypicalExcursions> recentPeaks_{}, recentAxisPeaks_{};
  float armAlong_ = kAxisProgress;  // the progress along an axis that starts an excursion
  std::size_t awaySince_ = 0;       // the frame the excursion under way armed
  std::array<std::size_t, kTypicalExcursions> recentFrames_{};  // their frames, arming to back
  std::size_t recentCount_ = 0, recentNext_ = 0;
  AngleExtent extent_;
  MotionAngles rangeSum_{};
  std::size_t ownFrames_ = 0, rangedCount_ = 0;  // rangedCount_: the repetitions with a range
  OwnMotion own_;
  std::vector<MotionAngles> angles_;  // per frame, as smoothed_; capacity ownFrames
  OwnRepeats ownRepeats_{};
  std::size_t expertAtEnd_ = 0;
};

}  // namespace tandem
