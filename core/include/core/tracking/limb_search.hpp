#pragma once
// Finding the person's limbs where the fit has nothing to go on (SPEC §4 "re-initialisation"):
//  - placePerson(): the standing pose placed on a newly found person (the torso from the points
//    under the head's top, the turn from the two shins), the limbs then pointed at the geodesic
//    extrema of the body's surface graph (Plagemann et al., ICRA 2010: hands, feet) found by
//    Dijkstra from the torso over the person's grid cells;
//  - recoverLimbs(): a single limb that lost its points, whose drawn surface the depth mostly
//    contradicts, an arm whose depth the model leaves unexplained, or an arm whose forearm is
//    folded back onto its upper arm, searched for the same way (two-bone inverse kinematics to an
//    extremum, the bend scored on the depth; for an arm, the resting arm too) and replaced only
//    where the whole body drawn with it agrees better with the measured depth; an arm reaching
//    towards the sensor (a hand's worth of points well in front of the torso, its hand far from
//    them) is placed on the farthest of those points wherever that explains more of its points;
//    an arm whose forearm's points form a line well in front of the torso (the upper arm swung
//    towards the sensor, hidden behind the forearm) is tried with its elbow on that line.
// \context configure() allocates every buffer; the rest allocates nothing. One per tracker.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/depth_frame.hpp"
#include "core/skeleton.hpp"
#include "core/tracking/body_model.hpp"
#include "core/tracking/visibility.hpp"

namespace tandem::tracking {

class ModelFit;
class Segmenter;

struct RecoveryOptions {
  float support = 0.3f;  // a limb segment seen less than this is searched for afresh
  float shown = 0.5f;    // ... or whose drawn surface the depth confirms in fewer cells
  DepthAgreement agreement;
  int bridgePx = 6;  // the segmentation's bridge across missing pixels (SegmentationOptions)
};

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

class LimbSearch {
 public:
  void configure(const Intrinsics& in, const Segmenter& seg, std::size_t maxPoints,
                 const RecoveryOptions& options);
  void reset() noexcept;

  // The standing pose on the person whose head's top lies at height `top` along the room's up;
  // false when too few points lie on the torso so placed.
  bool placePerson(ModelFit& fit, const Segmenter& seg, float top) noexcept;
  // Leaves the points assigned to the pose; true when it moved a limb (then they are stale).
  // partShown: last frame's depth agreement per part (ModelDepth::partAgreement).
  bool recoverLimbs(ModelFit& fit, const Segmenter& seg, ModelDepth& view,
                    const std::array<float, kPartCount>& partShown) noexcept;

 private:
  void geodesicExtrema(const ModelFit& fit, const Segmenter& seg) noexcept;
  void pointLimbsAtExtrema(ModelFit& fit) noexcept;
  bool recoverChain(ModelFit& fit, const Segmenter& seg, ModelDepth& view,
                    std::size_t chain) noexcept;
  // An arm (0 left, 1 right) reaching towards the sensor: at least minPoints of the person's
  // points lie well in front of the torso on the arm's side within its reach; `hand` is the
  // farthest of them from the shoulder (forward_reach.cpp).
  bool forwardReach(const ModelFit& fit, std::size_t arm, std::size_t minPoints,
                    Vec3& hand) const noexcept;
  // An arm's elbow and wrist.
  struct ArmPlacement {
    Vec3 elbow = Vec3::Zero(), wrist = Vec3::Zero();
  };
  // An arm (0 left, 1 right) whose forearm lies well in front of the torso: at least minPoints of
  // the person's points there on the arm's side form a line; the placements with the elbow on
  // that line, the upper arm's length from the shoulder, the forearm along it (0-2 of them;
  // arm_along_ray.cpp).
  std::size_t armAlongRay(const ModelFit& fit, std::size_t arm, std::size_t minPoints,
                          std::array<ArmPlacement, 2>& placements) const noexcept;
  // The grid cells a limb from root through joints covers, widened by its radius.
  GridBox gridBox(const Segmenter& seg, const Vec3& root, const std::array<Vec3, 3>& joints,
                  float radius) const noexcept;
  // The drawn body's agreement with the measured depth over a region (see the definition).
  int depthAgreement(const ModelFit& fit, const Segmenter& seg, ModelDepth& view,
                     const GridBox& box) const noexcept;

  Intrinsics in_;
  RecoveryOptions options_;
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
  // Per arm, this frame's hand in front of the torso (forwardReach()), when one was found.
  std::array<Vec3, 2> reachHand_{};
  std::array<bool, 2> reaching_{};
  // Per arm, this frame's placements along its forearm's line (armAlongRay()).
  std::array<std::array<ArmPlacement, 2>, 2> alongRay_{};
  std::array<std::size_t, 2> alongRayCount_{};
  // Limb recovery: the points within reach of one limb and their distance to the rest of the body.
  std::vector<std::int32_t> near_;
  std::vector<float> nearOther_;
  std::size_t nearCount_ = 0;
  std::uint32_t recoverTick_ = 0;
};

}  // namespace tandem::tracking
