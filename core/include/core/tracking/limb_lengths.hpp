#pragma once
// The person's own torso width and arm length, measured while they are first tracked (SPEC §4:
// lengths from the stature through Winter's proportions, then from this person): the torso's
// half-width from the spread of its points across the spine over the first frames, the arms'
// length (the median over the first 2 s of straight, well seen arms, shoulder to fingertips)
// against the proportional one. Each is applied to the body model when its window ends.
// \context allocates nothing. One per tracker.

#include <array>
#include <cstddef>

#include "core/depth_frame.hpp"
#include "core/skeleton.hpp"

namespace tandem::tracking {

class ModelFit;

class LimbLengths {
 public:
  // in: the depth's intrinsics; stride: the segmentation grid's (cells at the image's edge may be
  // the cut-off body).
  void configure(const Intrinsics& in, int stride);
  // A newly found person: nothing measured.
  void reset() noexcept;

  // Frame `frame` (0: first sight) of the fit, before its states: the torso's half-width is
  // sampled in the first widthFrames frames and set on the model at the last of them.
  void measureWidth(ModelFit& fit, int frame, int widthFrames) noexcept;
  // After the states (the parts' support): the arms sampled in the first armFrames frames and
  // scaled at the last of them.
  void measureArms(ModelFit& fit, int frame, int armFrames) noexcept;

  float armScale() const { return armScale_; }  // 1 until measured

 private:
  void sampleWidth(const ModelFit& fit) noexcept;
  void sampleArms(const ModelFit& fit) noexcept;
  bool insideView(const Vec3& p) const noexcept;

  Intrinsics in_;
  int stride_ = 1;
  float widthSum_ = 0;
  int widthFrames_ = 0;
  // Arm length samples (shoulder to fingertips over the model's, one per straight, well seen arm
  // and frame) of the learning window; their median scales the arms.
  std::array<float, 128> armSamples_{};
  std::size_t armSampleCount_ = 0;
  float armScale_ = 1.0f;
};

}  // namespace tandem::tracking
