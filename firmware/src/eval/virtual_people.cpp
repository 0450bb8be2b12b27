#include "eval/virtual_people.hpp"

#include "demo/demo_run.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::eval {

using namespace tandem::virt;

PersonVariation evaluationPerson(std::size_t k, std::size_t count) {
  PersonVariation v = PersonVariation::fromSeed(2 + k);
  const float t = count > 1 ? float(k) / float(count - 1) : 0.5f;
  v.shape.stature = 1.55f + 0.40f * t;
  v.posture.lean += (k % 2 ? -3.0f : 3.0f) * (0.4f + 0.6f * t);
  return v;
}

FrontRecording recordFrontSensor(Exercise exercise, bool mistake, const PersonVariation& person,
                                 std::uint64_t sensorSeed, const StillPerforming& performing,
                                 std::uint64_t framesAfter) {
  ManualClock clock;
  auto perf = std::make_shared<Performance>(exerciseClip(exercise, mistake), person);
  VirtualRoom room(perf, clock);
  VirtualKinectOptions o;
  o.placement = *namedPlacement("front");
  o.seed = sensorSeed;
  o.intrinsics = demo::halfResolution(kinectV1Intrinsics());
  VirtualKinect k(room, o);
  FrontRecording r;
  r.performance = perf;
  r.up = -k.gravity().value_or(Vec3(0, -1, 0)).normalized();
  std::uint64_t frames = 0;
  while (frames < 30 * 120 && performing(*perf, frames, k.frameTimeUs(frames))) ++frames;
  frames += framesAfter;
  r.skeletons.reserve(frames);
  r.frameTimesUs.reserve(frames);
  for (std::uint64_t f = 0; f < frames; ++f) {
    k.renderFrame(f);
    r.skeletons.push_back(k.sdkSkeleton());
    r.frameTimesUs.push_back(k.frameTimeUs(f));
  }
  return r;
}

}  // namespace tandem::eval
