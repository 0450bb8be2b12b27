#pragma once
// The user's body frame (SPEC §5, §7 "Body frame"; paper II-B): x across the body (the person's
// left to right), y up, z = x cross y. Every voted skeleton is rotated into it before grading, so
// that a user and an expert recorded with different sensor placements compare.
//
// The paper's frame (kept for its method): x along the hips (HipLeft to HipRight), y the spine
// made orthogonal to x, from the median of a recording's first frames.
// The product's frame (SPEC §7.1): up from gravity (the accelerometer) or the floor where known,
// else the whole body's line (mid-ankles to ShoulderCenter: a few degrees of trunk lean tilt it by
// less than half of that, and the 10 cm lower spine's jitter not at all) where both feet are on
// the floor (ankles level within kFeetLevelM along it), else the spine; yaw from the hips and
// the shoulders together (twice the baseline of the hips alone); from the stillest second of a
// recording, each joint's median over its Tracked frames only.

#include <optional>
#include <span>

#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace tandem {

// Both feet on the floor: level feet lie within 1-2 cm, a foot raised in a leg raise 20-80 cm
// above the other (doc/tuning.md "Grading").
inline constexpr float kFeetLevelM = 0.05f;

struct BodyFrame {
  Mat3 rotation = Mat3::Identity();  // rows: the body axes x, y, z in the sensor frame
  Vec3 origin = Vec3::Zero();        // HipCenter of the calibration pose

  Vec3 toBody(const Vec3& p) const { return rotation * (p - origin); }
};

// The product's frame from one (averaged) standing skeleton. `up` is the floor's up direction in
// the same frame (from the accelerometer: minus gravity); without it the body's line is used
// (the spine where the ankles are not Tracked). Fails when the hips coincide or the up direction
// lies along the body's width.
Result<BodyFrame> bodyFrameFrom(const Skeleton& standing, std::optional<Vec3> up = std::nullopt);

// The paper's frame: x along the hips, y the spine (or `up`) made orthogonal to x.
Result<BodyFrame> paperBodyFrameFrom(const Skeleton& standing,
                                     std::optional<Vec3> up = std::nullopt);

// The paper's frame of a single-sensor recording: from the joint-wise median of its first frames.
Result<BodyFrame> bodyFrameOfRecording(std::span<const Skeleton> frames,
                                       std::size_t leadingFrames = 30);

// The first frame and the length of the stillest `length` frames of a recording (the least
// summed variance of the joints Tracked throughout); the whole recording when it is shorter.
struct FrameRange {
  std::size_t begin = 0, count = 0;
};
FrameRange stillestFrames(std::span<const Skeleton> frames, std::size_t length = 30);

// The product's frame of a single-sensor recording: from its stillest second, Tracked joints only.
Result<BodyFrame> robustBodyFrameOfRecording(std::span<const Skeleton> frames,
                                             std::optional<Vec3> up = std::nullopt);

void toBodyFrame(const Skeleton& in, const BodyFrame& frame, Skeleton& out) noexcept;

// Joint-wise median of the positions of several skeletons (robust against a few mistracked
// frames). States: Tracked where most frames tracked the joint.
Skeleton medianSkeleton(std::span<const Skeleton> frames);

// The same over each joint's Tracked frames only (all frames where a joint was never Tracked;
// such a joint is reported Inferred).
Skeleton trackedMedianSkeleton(std::span<const Skeleton> frames);

}  // namespace tandem
