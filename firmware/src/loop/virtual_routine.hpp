#pragma once
// An expert routine made by the virtual Kinect (SPEC §9: "the six exercises ship as routines made
// by the virtual Kinect"): the canonical virtual person (seed 0: 1.75 m, no time warp) performing
// one exercise, seen by the front sensor at skeleton level, turned into its own body frame.
// \context control thread (renders and allocates).

#include <vector>

#include "core/routine.hpp"
#include "virtual_kinect/camera.hpp"
#include "virtual_kinect/motion.hpp"

namespace tandem::loop {

// seconds <= 0: one repetition of the exercise. The depth image serves only the SDK model's
// visibility: a smaller one (tests) gives nearly the same skeletons, faster.
Result<Routine> virtualRoutine(virt::Exercise exercise, double seconds = 0,
                               const Intrinsics& intrinsics = virt::kinectV1Intrinsics());

// A take of a virtual expert as `tandem record --source virtual` records it: the person of that
// seed (0: the canonical expert) performing the exercise correctly, seen by the front sensor at
// skeleton level, frames in the sensor's frame at 30 Hz from timestamp 0. seconds <= 0: one
// repetition.
Result<std::vector<Skeleton>> virtualTake(
    virt::Exercise exercise, double seconds, std::uint64_t person = 0,
    const Intrinsics& intrinsics = virt::kinectV1Intrinsics());

// What to do in each exercise, for the step caption.
std::string_view exerciseCaption(virt::Exercise exercise);

}  // namespace tandem::loop
