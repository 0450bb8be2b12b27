#pragma once
// The articulated body fitted to the person's depth points (SPEC §4; in the spirit of Ganapathi
// et al., ECCV 2012): every point is assigned to its nearest part of the pose (ICP's
// correspondence step), then the parts are fitted root outwards, each from its parent's end: the
// torso by robust rigid ICP, the head from its points, each limb segment as the principal
// direction of its points seen from its joint, its length held to the model's, knees and elbows
// within their range of motion. The caller runs a few rounds of assign() and the fits per frame.
// \context configure() allocates every buffer; the rest allocates nothing. One per tracker.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/depth_frame.hpp"
#include "core/skeleton.hpp"
#include "core/tracking/body_model.hpp"

namespace tandem::tracking {

class Segmenter;

// The pose (camera frame): the joints, the torso's axes and each limb segment's direction in the
// torso's frame (what an unseen limb keeps).
struct BodyPose {
  std::array<Vec3, kJointCount> joint{};
  Vec3 up = Vec3(0, -1, 0), left = Vec3(1, 0, 0), fwd = Vec3(0, 0, -1);
  std::array<Vec3, kJointCount> localDir{};
  // Columns left, up, forward: torso frame -> camera frame.
  Mat3 frame() const { return (Mat3() << left, up, fwd).finished(); }
};

// The greatest height(p) over the points within band of the vertical line through `through`
// (across the view: orthogonal to up and to the line of sight); -1e9 when none lies there. The
// head's top when the line is the body's axis: a hand raised beside the head does not count.
template <class Height>
float highestNearAxis(std::span<const Vec3> points, const Vec3& up, const Vec3& through, float band,
                      const Height& height) {
  const Vec3 across = up.cross(through).normalized();
  const float axis = across.dot(through);
  float top = -1e9f;
  for (const Vec3& p : points)
    if (std::fabs(across.dot(p) - axis) < band) top = std::max(top, height(p));
  return top;
}

class ModelFit {
 public:
  void configure(const Intrinsics& in, std::size_t maxPoints, float outlierM);
  void reset(const BodyModel& model) noexcept;

  // The person's points of this frame, evenly subsampled to at most maxPoints.
  void gatherPoints(const Segmenter& seg) noexcept;
  // Each point to its nearest part within outlierM (else unexplained); counts per part.
  void assign() noexcept;
  // One round of the fit; false when the torso has too few points (the fit is lost).
  bool fitTorso(const Segmenter& seg) noexcept;
  void fitHead() noexcept;
  void fitLimbs() noexcept;
  // The torso's joints from HipCenter and the axes (the model's proportions).
  void placeTorsoJoints() noexcept;
  // Per part, its points against those its visible area would give at its depth (support()).
  void measureSupport() noexcept;

  // Distance of a camera-frame point to a part's surface in the current pose.
  float partDistance(std::size_t part, const Vec3& p) const noexcept;

  BodyModel& model() { return model_; }
  const BodyModel& model() const { return model_; }
  BodyPose& pose() { return pose_; }
  const BodyPose& pose() const { return pose_; }
  std::span<const Vec3> points() const { return {points_.data(), count_}; }
  // Per point, its part (-1: unexplained) and its distance to it, from the last assign().
  std::span<const std::int8_t> parts() const { return {part_.data(), count_}; }
  std::span<const float> distances() const { return {dist_.data(), count_}; }
  std::size_t partPoints(Part p) const { return partPoints_[static_cast<std::size_t>(p)]; }
  const std::array<std::size_t, kPartCount>& partPoints() const { return partPoints_; }
  const std::array<float, kPartCount>& support() const { return support_; }
  float support(Part p) const { return support_[static_cast<std::size_t>(p)]; }
  float pointStride() const { return pointStride_; }  // grid cells per point along one axis
  float residualM() const { return residualM_; }      // explained points' mean distance
  float unexplainedFraction() const { return unexplained_; }

 private:
  std::size_t weightedScatter(Part part, const Vec3& from, float shift, Mat3& scatter,
                              Vec3& sum) const noexcept;
  void fitChain(Part upper, Part lower, std::size_t root, std::size_t mid, std::size_t end,
                std::size_t tip, bool arm) noexcept;
  void fitFoot(Part part, std::size_t knee, std::size_t ankle, std::size_t tip) noexcept;

  Intrinsics in_;
  std::size_t maxPoints_ = 0;
  float outlierM_ = 0.15f;
  BodyModel model_;
  BodyPose pose_;
  // Points of the person this frame (camera frame) and their assignment.
  std::vector<Vec3> points_;
  std::vector<std::int8_t> part_;
  std::vector<float> dist_;
  std::size_t count_ = 0;
  float pointStride_ = 1;
  // The same points by coordinate (x, y, z blocks of maxPoints) and one part's distance to each:
  // assign() runs a part over all points in vector loops.
  std::vector<float> coords_;
  std::vector<float> partDist_;
  std::array<std::size_t, kPartCount> partPoints_{};
  std::array<float, kPartCount> support_{};
  float residualM_ = 0, unexplained_ = 0;
};

}  // namespace tandem::tracking
