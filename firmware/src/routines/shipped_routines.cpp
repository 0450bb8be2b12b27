#include "routines/shipped_routines.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/body_frame.hpp"
#include "core/routine_file.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::routines {
namespace {

struct Words {
  const char* name;
  const char* description;
  const char* caption;  // of each repetition
};

Words wordsOf(virt::Exercise e) {
  using virt::Exercise;
  switch (e) {
    case Exercise::BarCurl:
      return {"Bar curl",
              "Hold the bar with both hands, arms hanging.\nCurl it up to the chest and lower it "
              "again, upper arms still at your sides.",
              "Curl the bar up, elbows at your sides"};
    case Exercise::HorseStance:
      return {"Horse stance",
              "Step the feet apart, twice shoulder width.\nSink into the stance with the knees "
              "over the feet, then stand up again.",
              "Feet wide, sink down, knees over the feet"};
    case Exercise::Marching:
      return {"Marching", "March on the spot.\nLift each knee until the thigh is level.",
              "Lift the knee, thigh level"};
    case Exercise::VerticalPress:
      return {"Vertical press",
              "Press both hands up above the head and lower them again.\nKeep the back upright.",
              "Press up, back upright"};
    case Exercise::BrushKnee:
      return {"Brush knee",
              "Tai Chi: step forward, brush the hand past the knee and push with the other hand."
              "\nKeep the upper body upright.",
              "Step, brush past the knee, push"};
    case Exercise::HorseMane:
      return {"Parting the horse's mane",
              "Tai Chi: turn the waist and step into a bow stance, parting the hands.\nThe upper "
              "hand stops at eye level.",
              "Turn, step into the bow stance, part the hands"};
  }
  return {"?", "", "?"};
}

}  // namespace

Result<Routine> makeShippedRoutine(virt::Exercise exercise) {
  using namespace virt;
  ManualClock clock;
  const PersonVariation person = PersonVariation::fromSeed(0);  // the canonical expert
  auto perf = std::make_shared<Performance>(exerciseClip(exercise, false), person);
  VirtualRoom room(perf, clock);
  VirtualKinectOptions o;
  o.placement = *namedPlacement("front");
  o.seed = 1;
  VirtualKinect sensor(room, o);
  const double cycle = exerciseClip(exercise, false).cycleSeconds() / person.tempo;
  const auto perRep = static_cast<std::uint32_t>(cycle * 30.0);
  const std::uint32_t frames = 2 * perRep;
  std::vector<Skeleton> seen;
  seen.reserve(frames);
  // The expert's true joints as a sensor that sees every one of them reports them: with the
  // skeleton model's jitter, without its occlusion episodes. Seen by a front sensor alone the
  // marcher's right leg snapped behind the body while the left knee hid it (frames 146-162: one
  // repetition found in two, a 113 degree hip target), and the curl's and the Tai Chi forms'
  // elbows and wrists flipped; a routine without any jitter would narrow every user's dead zones
  // (SPEC §7.1: twice the jitter of both recordings) below a recorded template's.
  virt::SdkSkeletonModel seenWhole;
  seenWhole.configure(virt::SdkModelOptions{}, 1);
  std::array<virt::JointView, kJointCount> view{};
  for (std::uint64_t f = 0; f < frames; ++f) {
    sensor.renderFrame(f);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      view[j].truth = sensor.truth().sensor[j];
      view[j].visible = true;
    }
    Skeleton s;
    seenWhole.apply(view, f, sensor.truth().timestampUs, s);
    seen.push_back(s);
  }
  auto body = bodyFrameOfRecording(seen);
  if (!body) return std::unexpected(body.error());

  const Words w = wordsOf(exercise);
  Routine r;
  r.id = std::string(exerciseName(exercise));
  r.name = w.name;
  r.description = w.description;
  r.author = "Tandem: virtual Kinect, canonical 1.75 m person, every joint seen";
  r.version = 1;  // sessions are kept by the routine's content hash, which the remake changed
  r.recorded = "2026-12-24";
  r.nu = defaultSensitivity();
  r.frames.resize(seen.size());
  for (std::size_t k = 0; k < seen.size(); ++k) toBodyFrame(seen[k], *body, r.frames[k]);
  r.steps = {{0, perRep - 1, std::string(w.caption) + " (1 of 2)"},
             {perRep, frames - 1, std::string(w.caption) + " (2 of 2)"}};
  if (auto ok = validateRoutine(r); !ok) {
    return fail(ErrorCode::BadInput, r.id + ": " + ok.error().message);
  }
  return r;
}

}  // namespace tandem::routines
