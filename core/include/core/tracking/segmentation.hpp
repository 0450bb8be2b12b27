#pragma once
// Person segmentation for body tracking (SPEC §4 "find the person"): one depth frame in, the
// points of the person out, on a working grid of at most about 320 columns (every s-th pixel).
//  - the floor: a plane fitted to the depth by RANSAC, its normal held near "up" (from gravity when
//    given, else the image's up within 35 degrees); points within a few centimetres of it go;
//  - a background model per grid cell: the farthest depth that stayed put, learned from every cell
//    that is not the person and refreshed slowly; closer than it by more than the sensor's depth
//    step (quadratic in depth, like the Kinect's) is foreground;
//  - connected regions of foreground cells, neighbours joined when their depths differ by less
//    than a jump; the person is the largest region of a person's size (a human's height, width
//    and area), preferring the one tracked in the last frame; regions that face each other across a
//    few pixels without depth at nearly the same depth are one region when together they are a
//    person's size (an arm cut off at the armpit, a body cut across by the dropped edges of a
//    forearm); small regions lying inside the person's bounds (a forearm separated by a depth
//    jump) join it.
//  - the feet: the floor's band next to the person's own cells, above the floor's measured noise,
//    joins the person (the floor margin alone would cut a standing foot away);
// Input whose background is already removed (zeros) works: no floor, no background, one region.
// \context configure() allocates every buffer; segment() allocates nothing.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/depth_frame.hpp"
#include "core/skeleton.hpp"

namespace tandem::tracking {

struct SegmentationOptions {
  int maxGridWidth = 320;  // grid stride s = ceil(width / maxGridWidth)
  float minDepthM = 0.4f, maxDepthM = 4.5f;
  float floorMarginM = 0.04f;       // above the plane by less than this: floor
  float jumpM = 0.10f;              // neighbours join when depths differ by less than
  float jumpPerM2 = 0.015f;         //   jumpM + jumpPerM2 z^2 (the sensor's step grows with z^2)
  float backgroundTolM = 0.05f;     // background when within backgroundTolM + 0.01 z^2 of it
  float backgroundRate = 0.05f;     // slow refresh of a background cell per frame
  int backgroundAdoptFrames = 150;  // a new static object becomes background after this (5 s)
  float minPersonHeightM = 0.45f, maxPersonHeightM = 2.5f, maxPersonWidthM = 1.7f;
  float minPersonAreaM2 = 0.05f;
  // A region larger than any person shows the sensor is not one: a 2.2 m broad person with the
  // arms out covers about 1.2 m^2; a piece of the back wall that a person 1.9 m from the sensor
  // cuts to a person's width (before anything is background), 2.4 m^2.
  float maxPersonAreaM2 = 1.5f;
  // A region cut off from the person only by invalid pixels up to this wide joins it (the sensor
  // drops a few pixels along depth edges: between an arm and the torso's side, the armpit).
  int bridgePx = 6;
  // Feet: the floor margin cuts a foot standing on the floor away (its top lies 3-5 cm above the
  // floor). Cells of the floor's band up to footBandM, depth-connected to the person's own cells,
  // join the person when they stand above the floor by more than floorSpreads times the floor's
  // measured spread (its points' RMS height about the fitted plane; 3: all but 0.3 % of the floor's
  // points under it, for normal noise), at least minFootHeightM.
  float footBandM =
      0.12f;  // the top of a foot: under the ankle joint (Winter 0.039 H) + its radius
  float floorSpreads = 3.0f;
  float minFootHeightM = 0.01f;
};

struct Component {
  int label = 0;
  std::size_t cells = 0;
  float areaM2 = 0;
  Vec3 centroid = Vec3::Zero();
  float minUp = 0, maxUp = 0;                         // extent along up (m)
  Vec3 boxMin = Vec3::Zero(), boxMax = Vec3::Zero();  // camera frame
};

class Segmenter {
 public:
  void configure(const Intrinsics& in, const SegmentationOptions& options);
  void reset() noexcept;

  // up: the room's up in the camera frame (unit), when known from gravity.
  // Returns true when a person was found.
  bool segment(const DepthFrameView& frame, const std::optional<Vec3>& up) noexcept;

  int stride() const { return stride_; }
  int gridWidth() const { return gw_; }
  int gridHeight() const { return gh_; }
  // Person cells of the last frame (grid indices) and their camera-frame points.
  std::span<const std::int32_t> personCells() const { return {personCells_.data(), personCount_}; }
  const Vec3& point(std::int32_t cell) const { return points_[static_cast<std::size_t>(cell)]; }
  bool isPerson(std::int32_t cell) const {
    return label_[static_cast<std::size_t>(cell)] == personLabel_;
  }
  // The room's up (camera frame) used in the last frame: gravity, the floor's normal or image up.
  const Vec3& up() const { return up_; }
  bool floorFound() const { return floorValid_; }
  // Signed height above the floor (camera frame point), when the floor is known.
  float heightAboveFloor(const Vec3& p) const { return floorNormal_.dot(p) + floorOffset_; }
  // The floor's points' RMS height about the fitted plane (m), when the floor is known.
  float floorSpread() const { return floorSpread_; }
  // Above this height a point near the floor is not floor (the feet's cells, see footBandM).
  float footHeight() const;
  const Component& person() const { return person_; }
  std::size_t componentCount() const { return componentCount_; }
  std::span<const Component> components() const { return {components_.data(), componentCount_}; }

 private:
  void backProject(const DepthFrameView& frame) noexcept;
  void fitFloor(const std::optional<Vec3>& up) noexcept;
  void label() noexcept;
  void joinTouching() noexcept;
  void choosePerson() noexcept;
  void growFeet() noexcept;
  void updateBackground() noexcept;

  Intrinsics in_;
  SegmentationOptions options_;
  int stride_ = 1, gw_ = 0, gh_ = 0;
  std::vector<Vec3> points_;         // camera frame, z = 0 when no reading
  std::vector<std::uint8_t> fg_;     // foreground candidate
  std::vector<std::int32_t> label_;  // region label, 0 = none
  std::vector<std::int32_t> stack_;
  std::vector<float> background_;         // metres, 0 = unknown
  std::vector<std::uint16_t> nearCount_;  // frames a cell stayed in front of its background
  std::vector<Component> components_;
  std::vector<std::int32_t> groupOf_;  // joinTouching()'s union-find over stored components
  std::vector<std::int32_t> personCells_;
  std::vector<std::int32_t> sample_;
  std::size_t personCount_ = 0, componentCount_ = 0;
  std::int32_t personLabel_ = -1;
  Component person_;
  bool havePrevious_ = false;
  Vec3 previousCentroid_ = Vec3::Zero();
  Vec3 up_ = Vec3(0, -1, 0);
  Vec3 floorNormal_ = Vec3(0, -1, 0);
  float floorOffset_ = 0;
  float floorSpread_ = 0;
  bool floorValid_ = false;
  std::size_t floorScore_ = 0;
  std::uint32_t rng_ = 0x9e3779b9u;
};

}  // namespace tandem::tracking
