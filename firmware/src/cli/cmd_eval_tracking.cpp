// tandem eval tracking: the paper's tracking experiment (III-A) in simulation (SPEC §13). The
// virtual Kinect renders virtual people of different sizes and builds, facing the front sensor
// within 45 degrees, doing each exercise; body tracking (core/tracking) turns every depth frame
// into a skeleton, compared with the ground truth per joint. With two sensors the second stands
// 45 degrees further round; the two tracked skeletons are calibrated against each other over the
// first two seconds (core/calibration.hpp) and voted into one (core/voting.hpp), and the fused
// skeleton is compared with the front sensor's truth, against the front sensor alone.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/json.hpp"
#include "cli/number.hpp"
#include "cli/tracking_plot.hpp"
#include "core/calibration.hpp"
#include "core/tracking/body_tracker.hpp"
#include "core/voting.hpp"
#include "eval/tracking_real.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::cli {

namespace {

using namespace tandem::virt;

struct VirtualPerson {
  std::uint64_t seed;
  float stature, breadth, facingDeg;  // facing: the front sensor's azimuth around the person
};
constexpr VirtualPerson kPeople[] = {
    {11, 1.58f, 0.88f, 0.0f},
    {23, 1.76f, 1.04f, 30.0f},
    {37, 1.92f, 1.22f, -40.0f},
};

struct JointStats {
  std::size_t visible = 0, visibleWithin10 = 0, visibleNotTracked = 0;
  double visibleError = 0;
  std::size_t hidden = 0, hiddenTracked = 0;
  std::size_t tracked = 0, trackedWithin10 = 0;
  // Over the frames after calibration, every joint: the front sensor alone and the fused one.
  std::size_t compared = 0;
  double singleError = 0, fusedError = 0;
  void add(const JointStats& o) {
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
  }
};

struct ExerciseStats {
  std::string name;
  std::array<JointStats, kJointCount> joints{};
  JointStats all() const {
    JointStats s;
    for (const auto& j : joints) s.add(j);
    return s;
  }
  std::size_t frames = 0;
  double trackSeconds = 0;
  std::size_t calibrationsRefused = 0;
  std::string calibrationNote;
};

double ratio(std::size_t a, std::size_t b) {
  return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
}
double mean(double s, std::size_t n) {
  return n ? s / static_cast<double>(n) : 0.0;
}

// How the depth reaches the tracker: the Kinect v1's 640x480 with the room in view, or as other
// recordings come (another resolution, the background already removed).
struct DepthInput {
  int width = 640, height = 480;  // the intrinsics scale with the image (320x240: exactly half)
  bool personOnly = false;        // every pixel that does not show the person reads 0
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

void runPerson(Exercise ex, const VirtualPerson& vp, bool twoSensors, double seconds,
               const DepthInput& input, ExerciseStats& st, std::string& error) {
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
    if (!t) {
      error = t.error().message;
      return;
    }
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
}

void printStats(const char* label, const JointStats& s, double msPerFrame, bool two) {
  std::printf("%-16s %7.1f %8.1f %8.1f %8.1f %8.1f", label, 100.0 * mean(s.visibleError, s.visible),
              100.0 * ratio(s.visibleWithin10, s.visible), 100.0 * ratio(s.hiddenTracked, s.hidden),
              100.0 * ratio(s.visibleNotTracked, s.visible),
              100.0 * ratio(s.trackedWithin10, s.tracked));
  if (msPerFrame >= 0)
    std::printf(" %7.2f", msPerFrame);
  else
    std::printf("        ");
  if (two)
    std::printf(" %8.1f %8.1f", 100.0 * mean(s.singleError, s.compared),
                100.0 * mean(s.fusedError, s.compared));
  std::printf("\n");
}

void jsonStats(JsonWriter& j, const JointStats& s, bool two) {
  j.beginObject();
  j.key("visible_mean_error_m").value(mean(s.visibleError, s.visible));
  j.key("visible_within_10cm").value(ratio(s.visibleWithin10, s.visible));
  j.key("hidden_reported_tracked").value(ratio(s.hiddenTracked, s.hidden));
  j.key("visible_not_tracked").value(ratio(s.visibleNotTracked, s.visible));
  j.key("tracked_within_10cm").value(ratio(s.trackedWithin10, s.tracked));
  j.key("visible").value(s.visible);
  j.key("hidden").value(s.hidden);
  if (two) {
    j.key("single_mean_error_m").value(mean(s.singleError, s.compared));
    j.key("fused_mean_error_m").value(mean(s.fusedError, s.compared));
  }
  j.endObject();
}

std::string percent(double r) {
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", 100.0 * r);
  return b;
}

void jsonReal(JsonWriter& j, const eval::JointFigures& f) {
  j.beginObject();
  j.key("frames").value(f.frames);
  j.key("within_10cm").value(f.ratio());
  j.key("median_error_m").value(static_cast<double>(f.medianErrorM));
  j.key("mean_offset_m").beginArray();
  for (int a = 0; a < 3; ++a) j.value(static_cast<double>(f.meanOffsetM[a]));
  j.endArray();
  j.key("offset_spread_m").beginArray();
  for (int a = 0; a < 3; ++a) j.value(static_cast<double>(f.offsetSpreadM[a]));
  j.endArray();
  j.endObject();
}

// --real DIR: the tracker against the Kinect SDK's skeleton on UTD-MHAD's depth
// (eval/tracking_real.hpp).
int runRealTracking(const std::string& dir, const std::vector<int>& subjects,
                    const std::vector<int>& actions, bool json) {
  auto sequences = eval::listUtdMhad(dir, subjects, actions);
  if (!sequences) {
    std::fprintf(stderr, "tandem eval tracking: --real: %s\n", sequences.error().message.c_str());
    return kExitBadInput;
  }
  if (sequences->empty()) {
    std::fprintf(stderr, "tandem eval tracking: --real: no aA_sS_tT sequences%s in %s\n",
                 subjects.empty() && actions.empty() ? "" : " of those subjects and actions",
                 dir.c_str());
    return kExitBadInput;
  }
  auto report = eval::evaluateRealTracking(*sequences);
  if (!report) {
    std::fprintf(stderr, "tandem eval tracking: --real: %s\n", report.error().message.c_str());
    return kExitFailure;
  }
  const eval::RealTrackingReport& r = *report;
  if (json) {
    JsonWriter j;
    j.beginObject();
    j.key("sequences").value(r.sequences);
    j.key("frames").value(r.frames);
    j.key("ms_per_frame").value(r.msPerFrame);
    j.key("all");
    jsonReal(j, r.all);
    j.key("same_index_within_10cm").value(r.sameIndex.ratio());
    j.key("sequences_by_lag").beginArray();
    for (const std::size_t n : r.lagSequences) j.value(n);
    j.endArray();
    j.key("joints").beginObject();
    for (std::size_t k = 0; k < kJointCount; ++k) {
      j.key(jointName(k));
      jsonReal(j, r.joints[k]);
    }
    j.endObject();
    for (const auto* group : {&r.actions, &r.subjects}) {
      j.key(group == &r.actions ? "actions" : "subjects").beginObject();
      for (const auto& f : *group) j.key(f.name).value(f.ratio());
      j.endObject();
    }
    j.key("jitter_rms_m").beginObject();
    j.key("sequences").value(r.jitter.sequences);
    j.key("torso").value(r.jitter.torsoM);
    j.key("hands").value(r.jitter.handsM);
    j.key("sdk_torso").value(r.jitter.sdkTorsoM);
    j.key("sdk_hands").value(r.jitter.sdkHandsM);
    j.key("joints").beginObject();
    for (std::size_t k = 0; k < kJointCount; ++k) j.key(jointName(k)).value(r.jitter.jointM[k]);
    j.endObject();
    j.endObject();
    j.endObject();
    std::printf("%s\n", j.str().c_str());
    return kExitOk;
  }
  std::printf(
      "body tracking on real depth against the Kinect SDK's skeleton: %zu sequences, %zu "
      "frames, %.2f ms per frame\n",
      r.sequences, r.frames, r.msPerFrame);
  std::printf(
      "columns: within 10 cm (%%), median error (cm), mean offset in the body frame (cm: left, "
      "up,\n"
      "forward) and its spread (cm, standard deviation per axis)\n");
  auto row = [](const char* name, const eval::JointFigures& f) {
    std::printf("%-16s %6s %6.1f   %6.1f %6.1f %6.1f   %5.1f %5.1f %5.1f\n", name,
                percent(f.ratio()).c_str(), 100.0 * f.medianErrorM, 100.0 * f.meanOffsetM.x(),
                100.0 * f.meanOffsetM.y(), 100.0 * f.meanOffsetM.z(), 100.0 * f.offsetSpreadM.x(),
                100.0 * f.offsetSpreadM.y(), 100.0 * f.offsetSpreadM.z());
  };
  for (std::size_t k = 0; k < kJointCount; ++k) row(std::string(jointName(k)).c_str(), r.joints[k]);
  row("(all joints)", r.all);
  std::printf(
      "the SDK's stream lags the depth by 0 / 1 / 2 frames in %zu / %zu / %zu sequences (taken as "
      "it lags); depth frame k against the SDK's row k: %s %% of all joints within 10 cm\n",
      r.lagSequences[0], r.lagSequences[1], r.lagSequences[2],
      percent(r.sameIndex.ratio()).c_str());
  std::printf("== all joints within 10 cm, per action\n");
  for (const auto& f : r.actions)
    std::printf("%-20s %6s\n", f.name.c_str(), percent(f.ratio()).c_str());
  std::printf("== per subject\n");
  for (const auto& f : r.subjects)
    std::printf("%-20s %6s\n", f.name.c_str(), percent(f.ratio()).c_str());
  std::printf(
      "== jitter: frame-to-frame noise over the first second of %zu sequences, RMS (cm): ours, "
      "the SDK's\n",
      r.jitter.sequences);
  std::printf("torso %.2f %.2f, hands and wrists %.2f %.2f\n", 100.0 * r.jitter.torsoM,
              100.0 * r.jitter.sdkTorsoM, 100.0 * r.jitter.handsM, 100.0 * r.jitter.sdkHandsM);
  return kExitOk;
}

}  // namespace

int runEvalTracking(std::span<const std::string_view> args) {
  CommandLine line("eval tracking",
                   "Body tracking against the virtual Kinect's truth, one sensor or two.");
  std::optional<std::string> exercisesText, sensorsOption, peopleText, secondsText, plotPath,
      resolutionText, realDir, subjectsText, actionsText;
  bool json = false, personOnly = false;
  line.value("exercises", "all|NAME,...", exercisesText, "which exercises (default all)")
      .value("sensors", "front|front,left45", sensorsOption, "one sensor or two (default front)")
      .value("people", "N", peopleText, "how many of the three virtual people (default 3)")
      .value("seconds", "S", secondsText,
             "seconds per performance, 3..120 (default one cycle, at most 20)")
      .value("resolution", "WxH", resolutionText,
             "the depth image's size, 160x120..1280x960 (default 640x480)")
      .flag("background-removed", personOnly,
            "the depth outside the person reads 0, as in recordings cut to the person")
      .flag("json", json, "print JSON")
      .value("plot", "FILE.png", plotPath, "plot one sensor against two (needs front,left45)")
      .value("real", "DIR", realDir,
             "instead, real depth against the Kinect SDK's skeleton: a UTD-MHAD folder "
             "(aA_sS_tT/depth, reference.txt; e.g. ../shared/data/utd-mhad)")
      .value("subjects", "N,...", subjectsText, "with --real: only these subjects (default all)")
      .value("actions", "N,...", actionsText,
             "with --real: only these actions, 1..27 (default all)")
      .notes(
          "The people: 1.58 m slim facing the sensor, 1.76 m average turned 30 degrees to their\n"
          "left, 1.92 m broad turned 40 degrees to their right. Per exercise and per joint: mean\n"
          "error of the joints visible to the front sensor, the share of them within 10 cm,\n"
          "hidden joints reported Tracked, visible joints not reported Tracked, Tracked joints\n"
          "within 10 cm, time per frame. With front,left45 also the fused skeleton's error\n"
          "against the front sensor alone.\n"
          "With --real DIR: per joint the share within 10 cm of the SDK's joint, the median\n"
          "error and the signed mean offset in the body frame with its spread; per action and\n"
          "per subject the share of all joints; the joints' frame-to-frame noise (jitter) over "
          "each first second.");
  if (auto exit = line.parse(args)) return *exit;
  const auto bad = [&](const std::string& msg) { return line.usageError(msg); };
  if ((subjectsText || actionsText) && !realDir)
    return bad("--subjects and --actions go with --real");
  if (realDir) {
    // A list of whole numbers 1..99 separated by commas.
    auto numbers = [&](const std::optional<std::string>& text, const char* option,
                       std::vector<int>& out) {
      if (!text) return true;
      std::size_t pos = 0;
      while (pos <= text->size()) {
        const std::size_t comma = std::min(text->find(',', pos), text->size());
        auto v = parseNumber(text->substr(pos, comma - pos), option);
        if (!v || *v < 1 || *v > 99 || std::floor(*v) != *v) return false;
        out.push_back(static_cast<int>(*v));
        pos = comma + 1;
      }
      return true;
    };
    std::vector<int> subjects, actions;
    if (!numbers(subjectsText, "--subjects", subjects))
      return bad("--subjects are whole numbers 1..99 separated by commas, e.g. 1,2");
    if (!numbers(actionsText, "--actions", actions))
      return bad("--actions are whole numbers 1..99 separated by commas, e.g. 5,12");
    return runRealTracking(*realDir, subjects, actions, json);
  }
  std::vector<Exercise> exercises;
  const std::string exText = exercisesText.value_or("all");
  if (exText == "all") {
    exercises.assign(kExercises.begin(), kExercises.end());
  } else {
    std::size_t pos = 0;
    while (pos <= exText.size()) {
      const std::size_t comma = std::min(exText.find(',', pos), exText.size());
      const std::string name = exText.substr(pos, comma - pos);
      const auto ex = exerciseByName(name);
      if (!ex) return bad("unknown exercise '" + name + "' (tandem simulate --list names them)");
      exercises.push_back(*ex);
      pos = comma + 1;
    }
  }
  const std::string sensorsText = sensorsOption.value_or("front");
  if (sensorsText != "front" && sensorsText != "front,left45")
    return bad("--sensors is front or front,left45");
  const bool two = sensorsText == "front,left45";
  std::size_t people = 3;
  if (auto& p = peopleText) {
    auto v = parseNumber(*p, "--people");
    if (!v) return bad(v.error().message);
    if (*v < 1 || *v > 3 || std::floor(*v) != *v) return bad("--people must be 1, 2 or 3");
    people = static_cast<std::size_t>(*v);
  }
  double seconds = -1;
  if (auto& s = secondsText) {
    auto v = parseNumber(*s, "--seconds");
    if (!v) return bad(v.error().message);
    if (*v < 3 || *v > 120) return bad("--seconds must be within 3..120");
    seconds = *v;
  }
  DepthInput input;
  input.personOnly = personOnly;
  if (auto& r = resolutionText) {
    const std::size_t x = r->find('x');
    auto w = parseNumber(r->substr(0, x), "--resolution width");
    auto h = x == std::string::npos ? w : parseNumber(r->substr(x + 1), "--resolution height");
    if (x == std::string::npos || !w || !h || std::floor(*w) != *w || std::floor(*h) != *h ||
        *w < 160 || *w > 1280 || *h < 120 || *h > 960)
      return bad("--resolution is WxH, 160x120..1280x960, e.g. 320x240");
    input.width = static_cast<int>(*w);
    input.height = static_cast<int>(*h);
  }
  if (plotPath && !two)
    return bad("--plot compares one sensor with two: give --sensors front,left45");

  std::vector<ExerciseStats> stats;
  for (Exercise ex : exercises) {
    ExerciseStats st;
    st.name = std::string(exerciseName(ex));
    for (std::size_t p = 0; p < people; ++p) {
      std::string error;
      runPerson(ex, kPeople[p], two, seconds, input, st, error);
      if (!error.empty()) {
        std::fprintf(stderr, "tandem eval tracking: %s\n", error.c_str());
        return kExitFailure;
      }
    }
    stats.push_back(std::move(st));
  }
  std::array<JointStats, kJointCount> perJoint{};
  JointStats total;
  std::size_t frames = 0;
  double seconds_ = 0;
  for (const auto& st : stats) {
    for (std::size_t j = 0; j < kJointCount; ++j) perJoint[j].add(st.joints[j]);
    total.add(st.all());
    frames += st.frames;
    seconds_ += st.trackSeconds;
  }
  if (json) {
    JsonWriter j;
    j.beginObject();
    j.key("sensors").value(sensorsText);
    j.key("people").value(people);
    j.key("resolution").value(std::to_string(input.width) + "x" + std::to_string(input.height));
    j.key("background_removed").value(input.personOnly);
    j.key("frames").value(frames);
    j.key("ms_per_frame").value(1000.0 * mean(seconds_, frames));
    j.key("all");
    jsonStats(j, total, two);
    j.key("exercises").beginObject();
    for (const auto& st : stats) {
      j.key(st.name).beginObject();
      j.key("frames").value(st.frames);
      j.key("ms_per_frame").value(1000.0 * mean(st.trackSeconds, st.frames));
      if (two) j.key("calibrations_refused").value(st.calibrationsRefused);
      j.key("all");
      jsonStats(j, st.all(), two);
      j.key("joints").beginObject();
      for (std::size_t k = 0; k < kJointCount; ++k) {
        j.key(jointName(k));
        jsonStats(j, st.joints[k], two);
      }
      j.endObject();
      j.endObject();
    }
    j.endObject();
    j.key("joints").beginObject();
    for (std::size_t k = 0; k < kJointCount; ++k) {
      j.key(jointName(k));
      jsonStats(j, perJoint[k], two);
    }
    j.endObject();
    j.endObject();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf(
        "body tracking on the virtual Kinect: %zu people, sensors %s, %dx%d depth%s, %zu "
        "frames\n",
        people, sensorsText.c_str(), input.width, input.height,
        input.personOnly ? " (background removed)" : "", frames);
    std::printf(
        "columns: visible-joint mean error (cm), visible within 10 cm (%%), hidden reported "
        "Tracked (%%),\n"
        "visible not Tracked (%%), Tracked within 10 cm (%%), ms per frame%s\n",
        two ? ", all-joint mean error after calibration (cm): front sensor alone, fused" : "");
    std::printf("%-16s %7s %8s %8s %8s %8s %7s%s\n", "", "err", "vis<10", "hid->T", "vis!T", "T<10",
                "ms", two ? "   single    fused" : "");
    for (const auto& st : stats) {
      std::printf("== %s\n", st.name.c_str());
      for (std::size_t k = 0; k < kJointCount; ++k)
        printStats(std::string(jointName(k)).c_str(), st.joints[k], -1, two);
      printStats("(all joints)", st.all(), 1000.0 * mean(st.trackSeconds, st.frames), two);
      if (st.calibrationsRefused)
        std::printf(
            "   calibration refused for %zu of %zu people (%s): the true placement was used\n",
            st.calibrationsRefused, people, st.calibrationNote.c_str());
    }
    std::printf("== all exercises\n");
    for (std::size_t k = 0; k < kJointCount; ++k)
      printStats(std::string(jointName(k)).c_str(), perJoint[k], -1, two);
    printStats("(all joints)", total, 1000.0 * mean(seconds_, frames), two);
  }
  if (plotPath) {
    std::array<float, kJointCount> single{}, fused{};
    for (std::size_t k = 0; k < kJointCount; ++k) {
      single[k] = static_cast<float>(mean(perJoint[k].singleError, perJoint[k].compared));
      fused[k] = static_cast<float>(mean(perJoint[k].fusedError, perJoint[k].compared));
    }
    if (auto r = plotJointErrors(*plotPath, single, fused); !r) {
      std::fprintf(stderr, "tandem eval tracking: --plot: %s\n", r.error().message.c_str());
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace tandem::cli
