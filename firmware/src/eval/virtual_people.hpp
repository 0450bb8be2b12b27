#pragma once
// The virtual people of the grading and repetition evaluations and their recordings: what the
// front sensor's SDK-like skeleton (drivers/virtual) sees of one person doing one exercise.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/skeleton.hpp"
#include "virtual_kinect/motion.hpp"

namespace tandem::eval {

// Person k of count: statures spread over 1.55-1.95 m and a few degrees of trunk lean,
// alternating forward and back and growing to 3 degrees; tempo and the rest from the seed 2 + k.
virt::PersonVariation evaluationPerson(std::size_t k, std::size_t count);

struct FrontRecording {
  std::shared_ptr<const virt::Performance> performance;
  std::vector<Skeleton> skeletons;
  std::vector<std::int64_t> frameTimesUs;
  Vec3 up = Vec3(0, 1, 0);  // minus gravity in the sensor's frame (the accelerometer)
};

// Whether frame `frame` (taken at `frameTimeUs`) still belongs to the performance.
using StillPerforming =
    std::function<bool(const virt::Performance&, std::uint64_t frame, std::int64_t frameTimeUs)>;

// The front sensor in skeleton-level mode (visibility rendered at 320x240: the SDK model needs
// only visibility), from frame 0 while `performing` holds (at most two minutes), then
// `framesAfter` more.
FrontRecording recordFrontSensor(virt::Exercise exercise, bool mistake,
                                 const virt::PersonVariation& person, std::uint64_t sensorSeed,
                                 const StillPerforming& performing, std::uint64_t framesAfter);

}  // namespace tandem::eval
