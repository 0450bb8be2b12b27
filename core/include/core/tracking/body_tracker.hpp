#pragma once
// Body tracking (SPEC §4): one depth frame (mm, with its intrinsics) and optionally gravity in,
// the 20 Kinect v1 joints out, in the sensor's skeleton space (the Kinect SDK's and the virtual
// Kinect's: metres, +x to the sensor's left, +y up, +z into the scene), each with an honest state.
//
// Method, in the spirit of Ganapathi et al. (ECCV 2012), model-based, one room per step:
//  1. segmentation (segmentation.hpp: Segmenter): the person's depth points;
//  2. the model fit (model_fit.hpp: ModelFit): an articulated body (body_model.hpp) fitted to
//     those points by a few rounds of nearest-part assignment and per-part fits, root outwards;
//  3. search and recovery (limb_search.hpp: LimbSearch): the standing pose placed afresh when the
//     fit is lost or the person newly found, the limbs pointed at the geodesic extrema of the
//     body's surface; a single lost limb searched for the same way and kept only where the depth
//     agrees better; the person's own lengths (limb_lengths.hpp: LimbLengths) measured meanwhile;
//  4. states: a joint is Tracked only when its body part is supported by enough points and the
//     sensor sees that part at the joint: the fitted model drawn as the sensor sees it
//     (visibility.hpp), one of the joint's parts is the front-most surface around its image
//     position and the measured depth there agrees with that surface (not with the part behind
//     it) in at least as many cells as it contradicts it or shows a surface in front of the
//     joint's own skin (covered), its image position lies inside the view, and its limb is not
//     cut by the view's edge before it; otherwise Inferred (its limb keeps its last direction
//     relative to the torso); all NotTracked with no person;
//  5. output: the joints where TrackerConfig::joints says (the model's, or the Kinect SDK's:
//     sdk_joints.hpp), smoothed over time as the SDK smooths them (joint_smoother.hpp).
// \context create() allocates every buffer (sized from the intrinsics); track() never allocates,
// never throws; one tracker per sensor, one thread.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/depth_frame.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"
#include "core/tracking/body_model.hpp"
#include "core/tracking/hand_finder.hpp"
#include "core/tracking/joint_smoother.hpp"
#include "core/tracking/limb_lengths.hpp"
#include "core/tracking/limb_search.hpp"
#include "core/tracking/model_fit.hpp"
#include "core/tracking/sdk_joints.hpp"
#include "core/tracking/segmentation.hpp"
#include "core/tracking/visibility.hpp"

namespace tandem::tracking {

struct TrackerConfig {
  Intrinsics intrinsics;
  // Where the reported joints lie: the model's (the virtual Kinect's, and the shipped routines'
  // recorded from it: a skeleton is graded against one of the same definition), or the SDK's.
  JointDefinition joints = JointDefinition::Model;
  SmoothingOptions smoothing;  // the reported joints over time (joint_smoother.hpp)
  HandFinderOptions hands;     // the hands away from the body on the depth (hand_finder.hpp)
  SegmentationOptions segmentation;
  std::size_t maxPoints = 3000;  // person points fitted per frame (evenly subsampled)
  int fitIterations = 3;         // assignment + fit rounds per frame
  float outlierM = 0.15f;        // a point farther than this from every part is unexplained
  float lostFraction = 0.35f;    // more unexplained points than this: the fit is lost
  float minSupport = 0.2f;       // share of a part's expected points needed to call it seen
  float recoverSupport = 0.3f;   // a limb segment seen less than this is searched for afresh
  float recoverShown = 0.5f;     // ... or whose drawn surface the depth confirms in fewer cells
  int learnFrames = 15;          // frames after first sight that measure the torso's width
  int learnArmFrames = 60;       // frames after first sight that measure the arms' length (2 s)
  DepthAgreement agreement;      // measured depth on the model's surface (visibility.hpp)
  float partialArea = 0.6f;      // person region under this share of its recent mean: partial
  int partialHoldFrames = 5;     // a partial region holds the last pose at most this many frames
  float beyondPersonM = 0.15f;   // the body drawn this far above or below the person's points ...
  int outsideFrames = 2;         // ... in this many frames in a row: the fit is lost
  float foldedLegM = 0.15f;      // an ankle this far over its hip: folded (folded_leg.hpp)
  float statureGrowthM = 0.08f;  // an unmeasured person's stature this far off the typical one
  float statureSteadyM = 0.04f;  // ... measured within this of the frame before ...
  int statureSteadyFrames = 5;   // ... in this many frames in a row: the person is measured
};

struct TrackerDiagnostics {
  bool personFound = false;
  std::size_t maskCells = 0;  // person cells on the segmentation grid
  std::size_t pointsFitted = 0;
  float fitResidualM = 0;  // mean distance of the explained points to the model
  float unexplainedFraction = 0;
  bool reinitialised = false;  // this frame started from a fresh pose
  std::uint64_t reinitialisations = 0;
  float statureM = 0;
  float armScale = 1;  // learned arm length against the proportional one (1 until learned)
  std::array<float, kPartCount> support{};  // points / expected points per part
};

class BodyTracker {
 public:
  static Result<BodyTracker> create(const TrackerConfig& config);

  // Gravity: the accelerometer's reading (m/s^2) in the sensor's skeleton space as
  // FrameSource::gravity() reports it (pointing down); a reading that only makes sense in the
  // camera frame (x, y negated) is recognised (the sensor stands upright within 60 degrees).
  const Skeleton& track(const DepthFrameView& frame, const std::optional<Vec3>& gravity) noexcept;
  void reset() noexcept;

  const Skeleton& skeleton() const { return out_; }
  const TrackerDiagnostics& diagnostics() const { return diag_; }
  const BodyModel& model() const { return fit_.model(); }
  const Segmenter& segmenter() const { return seg_; }

 private:
  explicit BodyTracker(const TrackerConfig& config);
  bool wholePersonInView() const noexcept;
  bool initialise() noexcept;
  std::optional<float> measureStature() const noexcept;
  bool statureOutgrown() noexcept;
  bool bodyBeyondThePerson() const noexcept;
  void decideStates() noexcept;
  std::array<bool, kJointCount> cutByTheView(int margin) const noexcept;
  void placeBentLegsOnTheDepth(std::array<Vec3, kJointCount>& reported) const noexcept;
  bool foldedLegLosesTheFit() noexcept;

  TrackerConfig config_;
  Segmenter seg_;
  ModelFit fit_;         // the body model, its pose and the points it is fitted to
  LimbSearch search_;    // the pose placed afresh, lost limbs found again
  LimbLengths lengths_;  // the person's torso width and arm length
  ModelDepth view_;      // the fitted model as the sensor sees it, for the tracking states
  std::array<float, kPartCount> partShown_{};  // last frame's depth agreement per part
  // The person region's recent mean size (grid cells) and the frames the pose has been held
  // because the region shrank suddenly (a partial segmentation).
  float areaMean_ = 0;
  int heldFrames_ = 0;
  bool tracking_ = false;
  bool haveModel_ = false;
  bool statureMeasured_ = false;  // false: a typical adult's, until the person is seen whole
  int outsideFrames_ = 0;         // consecutive frames of bodyBeyondThePerson()
  float risingStatureM_ = 0;      // an unmeasured person's stature as last measured (0: none)
  int steadyStatureFrames_ = 0;   // ... and the frames in a row it has held within statureSteadyM
  int framesSinceInit_ = 0;

  Skeleton out_;
  std::array<Vec3, kJointCount> lastFinite_ = zeroJoints();  // the last output, all finite
  HandFinder hands_;  // the wrists and hands reported on the depth
  JointSmoother smoother_;
  TrackerDiagnostics diag_;
};

}  // namespace tandem::tracking
