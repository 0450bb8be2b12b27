#include "loop/virtual_routine.hpp"

#include <cmath>
#include <memory>

#include "core/body_frame.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::loop {

std::string_view exerciseCaption(virt::Exercise e) {
  using virt::Exercise;
  switch (e) {
    case Exercise::BarCurl:
      return "Curl the bar to your chest, elbows at your sides";
    case Exercise::HorseStance:
      return "Feet wide, sink into the horse stance";
    case Exercise::Marching:
      return "March on the spot, knees up to hip height";
    case Exercise::VerticalPress:
      return "Press both arms straight up, back upright";
    case Exercise::BrushKnee:
      return "Brush the knee, push forward with the other hand";
    case Exercise::HorseMane:
      return "Step and turn, part the horse's mane";
  }
  return "Follow the expert";
}

Result<std::vector<Skeleton>> virtualTake(virt::Exercise exercise, double seconds,
                                          std::uint64_t person, const Intrinsics& intrinsics) {
  using namespace virt;
  ManualClock clock;
  auto perf = std::make_shared<Performance>(exerciseClip(exercise, false),
                                            PersonVariation::fromSeed(person));
  VirtualRoom room(perf, clock);
  VirtualKinectOptions o;
  o.placement = *namedPlacement("front");
  o.seed = 0x5e11 + person;
  o.intrinsics = intrinsics;
  VirtualKinect k(room, o);
  const double length = seconds > 0 ? seconds : perf->cycleWallSeconds();
  const auto n = static_cast<std::size_t>(std::lround(length * 30.0));
  if (n < 30) return fail(ErrorCode::InvalidArgument, "a take needs at least one second");
  std::vector<Skeleton> sensor(n);
  for (std::size_t f = 0; f < n; ++f) {
    k.renderFrame(f);
    sensor[f] = k.sdkSkeleton();
  }
  return sensor;
}

Result<Routine> virtualRoutine(virt::Exercise exercise, double seconds,
                               const Intrinsics& intrinsics) {
  auto take = virtualTake(exercise, seconds, 0, intrinsics);
  if (!take) return fail(take.error().code, "a routine needs at least one second");
  const std::vector<Skeleton>& sensor = *take;
  const std::size_t n = sensor.size();
  auto frame = bodyFrameOfRecording(sensor);
  if (!frame) return std::unexpected(frame.error());
  Routine r;
  r.id = std::string(exerciseName(exercise));
  r.name = r.id;
  if (!r.name.empty())
    r.name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(r.name[0])));
  for (char& c : r.name)
    if (c == '-') c = ' ';
  r.description = "Made by the virtual Kinect: the canonical virtual expert, front sensor.";
  r.author = "tandem virtual Kinect";
  r.recorded = "2026-01-01";
  r.frames.resize(n);
  for (std::size_t f = 0; f < n; ++f) toBodyFrame(sensor[f], *frame, r.frames[f]);
  r.steps.push_back({0, static_cast<std::uint32_t>(n - 1), std::string(exerciseCaption(exercise))});
  return r;
}

}  // namespace tandem::loop
