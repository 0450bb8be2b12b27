#pragma once
// Body tracking (SPEC §4): one depth frame (mm, with its intrinsics) and optionally gravity in,
// the 20 Kinect v1 joints out, in the sensor's skeleton space (the Kinect SDK's and the virtual
// Kinect's: metres, +x to the sensor's left, +y up, +z into the scene), each with an honest state.
//
// Method, in the spirit of Ganapathi et al. (ECCV 2012), model-based:
//  1. segmentation (segmentation.hpp): the person's depth points;
//  2. an articulated body (body_model.hpp: a torso cylinder, head, and two capsules per limb,
//     lengths learned from this person when first found) fitted to those points: every point is
//     assigned to its nearest part of the predicted pose (ICP's correspondence step), then the
//     parts are fitted root outwards, each from its parent's end: the torso's centre and axes from
//     its points (principal axes, the person facing the sensor within 90 degrees fixes left and
//     right), each limb segment's direction as the principal direction of its points seen from its
//     joint, its length held to the learned one, knees and elbows within their range of motion;
//     a few rounds of assignment and fit per frame. The arms' length is measured from the person
//     in the first 2 s (straight, well seen arms), the torso's width in the first 0.5 s;
//  3. re-initialisation when the fit is lost (many points far from the model, or the person newly
//     found): the standing pose placed on the person, the limbs then pointed at the geodesic
//     extrema of the body's surface graph (Plagemann et al., ICRA 2010: hands, feet) found by
//     Dijkstra from the torso over the person's grid cells; a single limb that lost its points
//     (or whose drawn surface, step 4, the depth mostly contradicts) is searched for the same
//     way (two-bone inverse kinematics to an extremum, the bend scored on the depth) and
//     replaced when the new placement explains clearly more points;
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
#include "core/tracking/joint_smoother.hpp"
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
  float statureGrowthM = 0.08f;  // an unmeasured person's stature this far off the typical one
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
  // DepthSensor::gravity() reports it (pointing down); a reading that only makes sense in the
  // camera frame (x, y negated) is recognised (the sensor stands upright within 60 degrees).
  const Skeleton& track(const DepthFrameView& frame, const std::optional<Vec3>& gravity) noexcept;
  void reset() noexcept;

  const Skeleton& skeleton() const { return out_; }
  const TrackerDiagnostics& diagnostics() const { return diag_; }
  const BodyModel& model() const { return model_; }
  const Segmenter& segmenter() const { return seg_; }

 private:
  explicit BodyTracker(const TrackerConfig& config);
  void gatherPoints() noexcept;
  bool wholePersonInView() const noexcept;
  bool initialise() noexcept;
  std::optional<float> measureStature() const noexcept;
  bool statureOutgrown() const noexcept;
  bool bodyBeyondThePerson() const noexcept;
  void assign() noexcept;
  bool fitTorso() noexcept;
  void fitHead() noexcept;
  std::size_t weightedScatter(Part part, const Vec3& from, float shift, Mat3& scatter,
                              Vec3& sum) const noexcept;
  void fitChain(Part upper, Part lower, std::size_t root, std::size_t mid, std::size_t end,
                std::size_t tip, bool arm) noexcept;
  void fitFoot(Part part, std::size_t knee, std::size_t ankle, std::size_t tip) noexcept;
  void placeTorsoJoints() noexcept;
  void pointLimbsAtExtrema() noexcept;
  void geodesicExtrema() noexcept;
  // Leaves the points assigned to the pose; true when it moved a limb (then they are stale).
  bool recoverLimbs() noexcept;
  bool recoverChain(std::size_t chain) noexcept;
  void decideStates() noexcept;
  std::array<bool, kJointCount> cutByTheView(int margin) const noexcept;
  void learnWidth() noexcept;
  void learnArmLength() noexcept;
  bool insideView(const Vec3& p) const noexcept;
  // A region of the segmentation grid (inclusive cells; empty when x1 < x0).
  struct GridBox {
    int x0 = 1 << 20, y0 = 1 << 20, x1 = -1, y1 = -1;
    void extend(const GridBox& o) {
      x0 = std::min(x0, o.x0);
      y0 = std::min(y0, o.y0);
      x1 = std::max(x1, o.x1);
      y1 = std::max(y1, o.y1);
    }
  };
  // The grid cells a limb from root through joints covers, widened by its radius.
  GridBox gridBox(const Vec3& root, const std::array<Vec3, 3>& joints, float radius) const noexcept;
  // The drawn body's agreement with the measured depth over a region (see the definition).
  int depthAgreement(const GridBox& box) noexcept;
  float partDistance(std::size_t part, const Vec3& p) const noexcept;

  TrackerConfig config_;
  Segmenter seg_;
  BodyModel model_;
  ModelDepth view_;  // the fitted model as the sensor sees it, for the tracking states
  std::array<float, kPartCount> partShown_{};  // last frame's depth agreement per part

  // Points of the person this frame (camera frame) and their assignment.
  std::vector<Vec3> points_;
  std::vector<std::int8_t> part_;
  std::vector<float> dist_;
  std::size_t count_ = 0;
  float pointStride_ = 1;  // grid cells per fitted point along one axis (density)
  // The same points by coordinate (x, y, z blocks of maxPoints) and one part's distance to each:
  // assign() runs a part over all points in vector loops.
  std::vector<float> coords_;
  std::vector<float> partDist_;

  // Geodesic search on the person's grid cells.
  std::vector<float> geo_;
  struct HeapEntry {
    float key = 0;  // the cell's distance
    std::int32_t cell = 0;
  };
  std::vector<HeapEntry> heap_;
  std::vector<std::int32_t> heapPos_;
  std::vector<float> edge_;        // per cell, its step to the left, right, upper, lower neighbour
  std::vector<std::uint8_t> hop_;  // per cell and direction, the cells to that neighbour (a gap)
  std::vector<std::int32_t> piece_;     // per cell, its piece of the surface joined by steps
  std::vector<std::int32_t> stack_;     // cells still to visit while finding the pieces
  std::vector<std::size_t> pieceSize_;  // cells per piece
  std::array<Vec3, 8> extrema_{};
  std::size_t extremaCount_ = 0;
  // Limb recovery: the points within reach of one limb and their distance to the rest of the body.
  std::vector<std::int32_t> near_;
  std::vector<float> nearOther_;
  std::size_t nearCount_ = 0;
  std::uint32_t recoverTick_ = 0;
  // The person region's recent mean size (grid cells) and the frames the pose has been held
  // because the region shrank suddenly (a partial segmentation).
  float areaMean_ = 0;
  int heldFrames_ = 0;

  // Pose (camera frame): joints and the torso's axes.
  std::array<Vec3, kJointCount> joint_{};
  Vec3 up_ = Vec3(0, -1, 0), left_ = Vec3(1, 0, 0), fwd_ = Vec3(0, 0, -1);
  Vec3 torsoOffset_ = Vec3::Zero();  // torso points' axis centre from HipCenter, torso frame
  std::array<Vec3, kJointCount> localDir_{};  // limb directions in the torso frame
  bool tracking_ = false;
  bool haveModel_ = false;
  bool statureMeasured_ = false;  // false: a typical adult's, until the person is seen whole
  int outsideFrames_ = 0;         // consecutive frames of bodyBeyondThePerson()
  int framesSinceInit_ = 0;
  float widthSum_ = 0;
  int widthFrames_ = 0;
  std::array<std::size_t, kPartCount> partPoints_{};
  // Arm length samples (shoulder to fingertips over the model's, one per straight, well seen arm
  // and frame) of the learning window; their median scales the arms.
  std::array<float, 128> armSamples_{};
  std::size_t armSampleCount_ = 0;
  float armScale_ = 1.0f;

  Skeleton out_;
  std::array<Vec3, kJointCount> lastFinite_ = zeroJoints();  // the last output, all finite
  JointSmoother smoother_;
  TrackerDiagnostics diag_;
};

}  // namespace tandem::tracking
