#pragma once
// The virtual person's true repetitions and joint angles, against which the counted ones and the
// measured range of motion are checked (`tandem simulate`'s truth.json, `tandem eval reps`).
// One repetition is one whole cycle of the exercise's clip (it starts and ends in the start pose);
// a cycle the recording cuts short is not one. The angles are range_of_motion.hpp's, of the true
// joints in the person's true body frame (the room frame turned to x their left to right, y up,
// about HipCenter at the start).

#include <cstdint>
#include <span>
#include <vector>

#include "core/range_of_motion.hpp"
#include "core/repetitions.hpp"
#include "virtual_kinect/motion.hpp"

namespace tandem::virt {

struct RepetitionTruth {
  double cycleSeconds = 0;                  // the clip's, in performance time
  std::vector<RepetitionRange> repetitions;  // whole cycles: frames and true ranges
  std::vector<MotionAngles> angles;          // per frame, degrees
};

// frameTimesUs: the wall time of each frame.
RepetitionTruth repetitionTruth(const Performance& performance,
                                std::span<const std::int64_t> frameTimesUs);

// A room-frame skeleton (all joints Tracked) in the true body frame about `origin`.
Skeleton trueBodySkeleton(const std::array<Vec3, kJointCount>& room, const Vec3& origin);

}  // namespace tandem::virt
