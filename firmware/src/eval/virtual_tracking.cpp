#include "eval/virtual_tracking.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "core/calibration.hpp"
#include "core/tracking/body_tracker.hpp"
#include "core/voting.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::eval {

namespace {

using namespace tandem::virt;

struct VirtualPerson {
  std::uint64_t seed;
  float stature, breadth, facingDeg;  // facing: the front sensor's azimuth around the person
};
constexpr VirtualPerson kPeople[kVirtualTrackingPeople] = {
    {11, 1.58f, 0.88f, 0.0f},
    {23, 1.76f, 1.04f, 30.0f},
    {37, 1.92f, 1.22f, -40.0f},
};

Intrinsics scaledIntrinsics(const DepthInput& input) {
  Intrinsics in = kinectV1Intrinsics();
  const float sx = static_cast<float>(input.width) / static_cast<float>(in.width);
  const float sy = static_cast<float>(input.height) / static_cast<float>(in.height);
  // Pixel centres: the image's (cx + 0.5) scales, not cx itself.
  in.fx *= sx;
  in.fy *= sy;
  in.cx = (in.cx + 0.5f) * sx - 0.5f;
  in.cy = (in.cy + 0.5f) * sy - 0.5f;
  in.width = input.width;
  in.height = input.height;
  return in;
}

Placement placementAt(float azimuthDeg, const std::string& name) {
  const float a = azimuthDeg * 3.14159265f / 180.0f;
  Placement p;
  p.name = name;
  p.position = Vec3(3.1f * std::sin(a), 1.0f, 3.1f * std::cos(a));
  p.yawDeg = azimuthDeg;
  return p;
}

Result<void> runPerson(Exercise ex, const VirtualPerson& vp, bool twoSensors, double seconds,
                       const DepthInput& input, ExerciseStats& st) {
  PersonVariation person = PersonVariation::fromSeed(vp.seed);
  person.shape.stature = vp.stature;
  person.shape.breadth = vp.breadth;
  auto perf = std::make_shared<Performance>(exerciseClip(ex, false), person);
  const double duration = seconds > 0 ? seconds : std::min(perf->cycleWallSeconds(), 20.0);
  const auto frames = static_cast<std::uint64_t>(std::llround(duration * 30.0));
  ManualClock clock;
  VirtualRoom room(perf, clock);
  const std::size_t sensorCount = twoSensors ? 2 : 1;
  std::vector<std::unique_ptr<VirtualKinect>> sensors;
  std::vector<tracking::BodyTracker> trackers;
  for (std::size_t i = 0; i < sensorCount; ++i) {
    VirtualKinectOptions o;
    o.placement =
        placementAt(vp.facingDeg + 45.0f * static_cast<float>(i), i == 0 ? "front" : "side");
    o.seed = vp.seed * 131 + i + 1;
    o.intrinsics = scaledIntrinsics(input);
    sensors.push_back(std::make_unique<VirtualKinect>(room, o));
    tracking::TrackerConfig config;
    config.intrinsics = o.intrinsics;
    // The virtual Kinect's truth places the joints where the body model does (Winter's
    // proportions), not where the Kinect SDK reports them.
    config.joints = tracking::JointDefinition::Model;
    auto t = tracking::BodyTracker::create(config);
    if (!t) return std::unexpected(t.error());
    trackers.push_back(std::move(*t));
  }
  constexpr std::uint64_t kCalibrationFrames = 60;  // two seconds (SPEC §5)
  Calibrator calibrator(sensorCount, kCalibrationFrames);
  std::optional<Calibration> calibration;
  VotingSolver voting;
  std::array<Skeleton, 2> tracked{};
  std::array<Skeleton, 2> inMain{};
  std::vector<std::uint16_t> personOnly;
  for (std::uint64_t k = 0; k < frames; ++k) {
    for (std::size_t i = 0; i < sensorCount; ++i) {
      VirtualKinect& s = *sensors[i];
      s.renderFrame(k);
      std::span<const std::uint16_t> depth = s.renderer().millimetres();
      if (input.personOnly) {
        const auto parts = s.renderer().parts();
        personOnly.assign(depth.begin(), depth.end());
        for (std::size_t c = 0; c < personOnly.size(); ++c)
          if (parts[c] == BodyPart::None) personOnly[c] = 0;
        depth = personOnly;
      }
      const DepthFrameView view{depth, s.intrinsics(), s.truth().timestampUs,
                                static_cast<std::uint32_t>(k)};
      const auto t0 = std::chrono::steady_clock::now();
      tracked[i] = trackers[i].track(view, s.gravity());
      if (i == 0)
        st.trackSeconds +=
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    ++st.frames;
    const FrameTruth& truth = sensors[0]->truth();
    const Skeleton& single = tracked[0];
    for (std::size_t j = 0; j < kJointCount; ++j) {
      JointStats& js = st.joints[j];
      const double e = static_cast<double>((single.position[j] - truth.sensor[j]).norm());
      const bool isTracked = single.state[j] == TrackingState::Tracked;
      if (truth.visible[j]) {
        ++js.visible;
        js.visibleError += e;
        js.visibleWithin10 += e < 0.10;
        js.visibleNotTracked += !isTracked;
      } else {
        ++js.hidden;
        js.hiddenTracked += isTracked;
      }
      if (isTracked) {
        ++js.tracked;
        js.trackedWithin10 += e < 0.10;
      }
    }
    if (!twoSensors) continue;
    const FrameTruth& sideTruth = sensors[1]->truth();
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (sideTruth.visible[j]) continue;
      ++st.joints[j].sideHidden;
      st.joints[j].sideHiddenTracked += tracked[1].state[j] == TrackingState::Tracked;
    }
    if (k < kCalibrationFrames) {
      calibrator.add(std::span<const Skeleton>(tracked.data(), 2));
      if (k + 1 == kCalibrationFrames) {
        auto c = calibrator.solve({}, Vec3(-sensors[0]->gravity()->normalized()));
        if (c) {
          calibration = *c;
        } else {
          // Refused: say so and use the true placement so that the voting is still measured.
          ++st.calibrationsRefused;
          st.calibrationNote = c.error().message;
          Calibration truthCal;
          truthCal.sensorCount = 2;
          truthCal.sensorToMain[1] = RigidTransform{
              sensors[0]->roomToSensor().rotation * sensors[1]->roomToSensor().inverse().rotation,
              sensors[0]->roomToSensor().apply(sensors[1]->roomToSensor().inverse().translation)};
          for (std::size_t j = 1; j < kJointCount; ++j)
            truthCal.limbLengths[j] =
                (truth.sensor[j] - truth.sensor[static_cast<std::size_t>(parentOf(j))]).norm();
          calibration = truthCal;
        }
        voting.configure(2, calibration->limbLengths);
      }
      continue;
    }
    inMain[0] = tracked[0];
    inMain[1] = transformed(tracked[1], calibration->sensorToMain[1]);
    const Skeleton& fused = voting.vote(std::span<const Skeleton>(inMain.data(), 2));
    for (std::size_t j = 0; j < kJointCount; ++j) {
      JointStats& js = st.joints[j];
      ++js.compared;
      js.singleError += static_cast<double>((single.position[j] - truth.sensor[j]).norm());
      js.fusedError += static_cast<double>((fused.position[j] - truth.sensor[j]).norm());
    }
  }
  return {};
}

}  // namespace

void JointStats::add(const JointStats& o) {
  visible += o.visible;
  visibleWithin10 += o.visibleWithin10;
  visibleNotTracked += o.visibleNotTracked;
  visibleError += o.visibleError;
  hidden += o.hidden;
  hiddenTracked += o.hiddenTracked;
  tracked += o.tracked;
  trackedWithin10 += o.trackedWithin10;
  compared += o.compared;
  singleError += o.singleError;
  fusedError += o.fusedError;
  sideHidden += o.sideHidden;
  sideHiddenTracked += o.sideHiddenTracked;
}

JointStats ExerciseStats::all() const {
  JointStats s;
  for (const auto& j : joints) s.add(j);
  return s;
}

Result<VirtualTrackingReport> evaluateVirtualTracking(const VirtualTrackingOptions& options) {
  VirtualTrackingReport report;
  const std::size_t people = std::min(options.people, kVirtualTrackingPeople);
  for (Exercise ex : options.exercises) {
    ExerciseStats st;
    st.name = std::string(exerciseName(ex));
    for (std::size_t p = 0; p < people; ++p) {
      if (auto r = runPerson(ex, kPeople[p], options.twoSensors, options.seconds, options.input, st);
          !r)
        return std::unexpected(r.error());
    }
    for (std::size_t j = 0; j < kJointCount; ++j) report.joints[j].add(st.joints[j]);
    report.all.add(st.all());
    report.frames += st.frames;
    report.trackSeconds += st.trackSeconds;
    report.exercises.push_back(std::move(st));
  }
  return report;
}

}  // namespace tandem::eval
