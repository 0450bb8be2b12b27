#pragma once
// What the sensor would see of the fitted body (SPEC §4 "Tracked only where the sensor sees that
// body part"): the model's parts ray-cast into a z-buffer on the segmentation grid, keeping per
// cell the front-most part with its depth and the nearest surface of another part behind it.
// A joint is then judged against the observed depth alone, not against the fit's own assignment
// of points to parts: its part must be the front-most model surface around its image position,
// the depth measured there must agree with that surface (within the margin of SPEC §4's sensor
// noise, see DepthAgreement), and must not agree as well with the part behind it (a limb laid
// onto the torso's surface explains nothing the torso does not).
// \context configure() allocates; clear(), add*() and the queries allocate nothing. One per
// tracker, one thread.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/depth_frame.hpp"
#include "core/skeleton.hpp"
#include "core/tracking/body_model.hpp"

namespace tandem::tracking {

class Segmenter;

// How far the measured depth may lie from the model's surface and still be that surface: the fit's
// own tolerance plus three standard deviations of the Kinect v1's depth noise, which grows with
// the square of the range (Khoshelham & Oude Elberink, Sensors 2012: sigma ~ 1.4 mm z^2, z in m).
struct DepthAgreement {
  float fitM = 0.03f;          // the model's surface is itself approximate (radii from proportions)
  float noisePerM2 = 0.0045f;  // 3 sigma of the depth noise per m^2 of range
  // A surface nearer than a joint's skin by more than this covers the joint. Half the model's
  // margin: a joint placed a few centimetres shallow (a turned person's far hip, 5-15 cm nearer
  // than the truth) had the torso's surface in front of it agree within the full margin and was
  // Tracked while hidden (doc/tuning.md).
  float coverFitM = 0.015f;
  float at(float z) const { return fitM + noisePerM2 * z * z; }
  float cover(float z) const { return coverFitM + noisePerM2 * z * z; }
};

class ModelDepth {
 public:
  static constexpr std::int8_t kNone = -1;

  void configure(const Intrinsics& in, int stride, int gridWidth, int gridHeight);
  // Forgets the last render (only the cells it touched).
  void clear() noexcept;
  // A capsule: the segment a-b swept by radius r (a == b: a sphere). Camera frame, metres.
  void addCapsule(std::int8_t part, const Vec3& a, const Vec3& b, float r) noexcept;
  // An elliptic cylinder from base along unit axis for length len, half-axes halfA along unit
  // axisA and halfB along unit axisB (both orthogonal to axis), with flat ends.
  void addEllipticCylinder(std::int8_t part, const Vec3& base, const Vec3& axis, float len,
                           const Vec3& axisA, float halfA, const Vec3& axisB, float halfB) noexcept;

  // Observed support of a joint lying skin metres under its own surface and belonging to the
  // parts in partMask (bit k: part k), from the person cells within reach (grid cells) of its
  // image position: cells where one of its parts is the front-most model surface and the measured
  // depth agrees with it and not with the surface behind count for it (agree); cells where its
  // part is in front but the depth disagrees count against (disagree), and so do cells where the
  // measured person's surface lies nearer than the joint's own skin by more than the cover margin,
  // whichever part the model draws there (covered: a limb, or the joint's own part folded in front
  // of it). A joint whose image position lies outside the view has no evidence.
  struct Evidence {
    int agree = 0, disagree = 0, covered = 0;
  };
  // overlapMask: the joint's parts that meet and overlap at it, whose surfaces the depth cannot
  // tell apart there (the part behind the front one is not asked about when it is one of them).
  Evidence evidence(const Vec3& joint, float skin, std::uint32_t partMask,
                    std::uint32_t overlapMask, const Segmenter& seg, int reach,
                    const DepthAgreement& margin) const noexcept;
  // The grid cell a camera-frame point projects to; false when outside the view (or behind).
  bool cellOf(const Vec3& p, int& gx, int& gy) const noexcept;
  // Its image position lies inside the view, at least margin cells from the edge.
  bool inView(const Vec3& p, int margin) const noexcept;

  // The tracker's parts (body_model.hpp) in the pose given by its joints and torso axes (camera
  // frame): the torso an elliptic cylinder from below the hips to the shoulders, the head a
  // sphere, each limb segment a capsule, as the tracker fits them.
  void drawBody(const BodyModel& model, const std::array<Vec3, kJointCount>& joint, const Vec3& up,
                const Vec3& left, const Vec3& fwd) noexcept;

  // Per part, the share of the cells where it is the front-most surface in which the measured
  // depth agrees with it (a person cell within the margin): low for a part fitted into free
  // space or onto another surface. Parts with fewer than minCells such cells get 1 (unknown).
  void partAgreement(const Segmenter& seg, const DepthAgreement& margin, int minCells,
                     std::array<float, kPartCount>& share) const noexcept;

  std::int8_t frontPart(std::size_t cell) const { return front_[cell]; }
  float frontDepth(std::size_t cell) const { return z1_[cell]; }
  float behindDepth(std::size_t cell) const { return z2_[cell]; }

 private:
  struct Box {
    int x0, y0, x1, y1;  // inclusive grid cells
  };
  bool boxOf(const Vec3& a, const Vec3& b, float r, Box& box) noexcept;  // and marks it dirty
  Vec3 ray(int gx, int gy) const noexcept;  // unit direction through a grid cell's pixel
  void put(std::size_t cell, std::int8_t part, float z) noexcept;
  bool onTheFloor(int gx, int gy, std::size_t cell, const Vec3& measured, const Segmenter& seg,
                  const DepthAgreement& margin) const noexcept;

  Intrinsics in_;
  int stride_ = 1, gw_ = 0, gh_ = 0;
  std::vector<std::int8_t> front_, back_;  // the front-most part; the part behind it
  std::vector<float> z1_, z2_;             // front-most depth; nearest other part's depth behind it
  Box dirty_{0, 0, -1, -1};
};

}  // namespace tandem::tracking
