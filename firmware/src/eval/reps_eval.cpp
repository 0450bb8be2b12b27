#include "eval/reps_eval.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "core/calibration.hpp"
#include "core/routine.hpp"
#include "core/tracking/body_tracker.hpp"
#include "core/voting.hpp"
#include "demo/demo_run.hpp"
#include "eval/virtual_people.hpp"
#include "io/atomic_file.hpp"
#include "io/recording_input.hpp"
#include "virtual_kinect/repetition_truth.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::eval {
namespace {

namespace fs = std::filesystem;
using namespace tandem::virt;

struct VirtualRecording {
  std::vector<Skeleton> skeletons;
  RepetitionTruth truth;
  bool calibrated = true;  // false: the calibration was refused and the true placement used
};

// Two seconds of the start delay calibrate the sensors (SPEC §5).
constexpr std::uint64_t kCalibrationFrames = 60;

// The true placement of sensor 1 in the main sensor's frame and the true limb lengths, where
// the calibration refuses the frames.
Calibration trueCalibration(const VirtualKinect& main, const VirtualKinect& other) {
  Calibration c;
  c.sensorCount = 2;
  c.sensorToMain[1] =
      RigidTransform{main.roomToSensor().rotation * other.roomToSensor().inverse().rotation,
                     main.roomToSensor().apply(other.roomToSensor().inverse().translation)};
  const FrameTruth& t = main.truth();
  for (std::size_t j = 1; j < kJointCount; ++j)
    c.limbLengths[j] = (t.sensor[j] - t.sensor[static_cast<std::size_t>(parentOf(j))]).norm();
  return c;
}

// A performance kept from an earlier run (evaluateVirtualRepetitions' keepDir): its voted skeletons
// as TandemCsv, and a file beside them where its calibration was refused. Only the counting and the
// ranges change between such runs; the rendering and the tracker, which are nearly all of the time
// from depth, do not.
struct Kept {
  fs::path csv, refused;
};

Kept keptFiles(const std::string& dir, std::string_view name) {
  return {fs::path(dir) / (std::string(name) + ".csv"),
          fs::path(dir) / (std::string(name) + ".refused")};
}

Result<void> keep(const std::string& dir, std::string_view name, const VirtualRecording& r) {
  auto folder = io::DirFd::open(dir, true);
  if (!folder) return std::unexpected(folder.error());
  const Kept k = keptFiles(dir, name);
  if (auto w =
          io::writeFileAtomically(*folder, k.csv.filename().string(), encodeTandemCsv(r.skeletons));
      !w)
    return w;
  if (r.calibrated) return {};
  return io::writeFileAtomically(*folder, k.refused.filename().string(), std::string_view("\n"));
}

// `cycles` whole cycles of the exercise after the person's start delay, and half a second
// standing, as the box sees them: the voted skeleton (core/voting.hpp) of the front and left45
// sensors (the virtual scene's pair), each sensor's skeleton the SDK-like one or, from depth,
// the tracker's (at 640x480), calibrated on the first two seconds; and the truth of them.
// keepDir (not empty): the voted skeletons are read from there where an earlier run kept them
// under `name`, and kept there where not.
Result<VirtualRecording> perform(Exercise e, bool mistake, const PersonVariation& v, double cycles,
                                 std::uint64_t sensorSeed, bool depth, const std::string& keepDir,
                                 std::string_view name) {
  ManualClock clock;
  auto perf = std::make_shared<Performance>(exerciseClip(e, mistake), v);
  VirtualRoom room(perf, clock);
  std::array<std::unique_ptr<VirtualKinect>, 2> sensors;
  std::vector<tracking::BodyTracker> trackers;
  const bool kept = !keepDir.empty() && fs::exists(keptFiles(keepDir, name).csv);
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    VirtualKinectOptions o;
    o.placement = *namedPlacement(i == 0 ? "front" : "left45");
    o.seed = sensorSeed * 131 + i + 1;
    o.intrinsics = depth ? kinectV1Intrinsics() : demo::halfResolution(kinectV1Intrinsics());
    sensors[i] = std::make_unique<VirtualKinect>(room, o);
    if (depth && !kept) {
      tracking::TrackerConfig config;
      config.intrinsics = o.intrinsics;
      config.joints = tracking::JointDefinition::Model;  // where the virtual truth puts them
      auto t = tracking::BodyTracker::create(config);
      if (!t) return std::unexpected(t.error());
      trackers.push_back(std::move(*t));
    }
  }
  std::uint64_t frames = 0;
  const VirtualKinect& front = *sensors[0];
  while (frames < 30 * 120 &&
         perf->performanceSeconds(double(front.frameTimeUs(frames)) * 1e-6) <
             cycles * perf->clipCycleSeconds())
    ++frames;
  frames += 15;
  std::vector<std::int64_t> times(frames);
  for (std::uint64_t f = 0; f < frames; ++f) times[f] = front.frameTimeUs(f);
  VirtualRecording r;
  r.truth = repetitionTruth(*perf, times);
  if (kept) {
    const Kept k = keptFiles(keepDir, name);
    auto skeletons = io::loadRecording(k.csv.string(), SkeletonFormat::TandemCsv);
    if (!skeletons) return std::unexpected(skeletons.error());
    if (skeletons->size() != frames)
      return fail(ErrorCode::BadInput, k.csv.string() + ": kept by another version of the scene");
    r.skeletons = std::move(*skeletons);
    r.calibrated = !fs::exists(k.refused);
    return r;
  }
  std::vector<std::array<Skeleton, 2>> seen(frames);
  for (std::uint64_t f = 0; f < frames; ++f) {
    for (std::size_t i = 0; i < sensors.size(); ++i) {
      VirtualKinect& k = *sensors[i];
      k.renderFrame(f);
      if (depth) {
        const DepthFrameView view{k.renderer().millimetres(), k.intrinsics(), k.truth().timestampUs,
                                  static_cast<std::uint32_t>(f)};
        seen[f][i] = trackers[i].track(view, k.gravity());
      } else {
        seen[f][i] = k.sdkSkeleton();
      }
    }
  }
  Calibrator calibrator(2, kCalibrationFrames);
  for (std::uint64_t f = 0; f < std::min(frames, kCalibrationFrames); ++f) calibrator.add(seen[f]);
  auto calibration = calibrator.solve({}, Vec3(-front.gravity().value_or(Vec3(0, -1, 0)).normalized()));
  if (!calibration) {
    r.calibrated = false;
    calibration = trueCalibration(front, *sensors[1]);
  }
  VotingSolver voting;
  voting.configure(2, calibration->limbLengths);
  r.skeletons.reserve(frames);
  std::array<Skeleton, 2> inMain;
  for (const auto& pair : seen) {
    inMain[0] = pair[0];
    inMain[1] = transformed(pair[1], calibration->sensorToMain[1]);
    r.skeletons.push_back(voting.vote(inMain));
  }
  if (!keepDir.empty())
    if (auto w = keep(keepDir, name, r); !w) return std::unexpected(w.error());
  return r;
}

}  // namespace

Result<std::vector<VirtualRepGroup>> evaluateVirtualRepetitions(std::size_t people, bool depth,
                                                                std::string_view only,
                                                                const std::string& keepDir) {
  if (!only.empty() && !exerciseByName(only))
    return fail(ErrorCode::InvalidArgument, "unknown exercise '" + std::string(only) + "'");
  std::vector<VirtualRepGroup> groups;
  PersonVariation expertPerson = PersonVariation::fromSeed(1);
  expertPerson.shape.stature = 1.80f;
  for (Exercise e : kExercises) {
    if (!only.empty() && exerciseName(e) != only) continue;
    VirtualRepGroup g;
    g.exercise = std::string(exerciseName(e));
    const std::string source = depth ? "depth" : "skeletons";
    // The expert's recording is a routine's, and a routine is recorded as skeletons (the
    // shipped ones: routines/shipped_routines.hpp), so from depth too the counter's model, the
    // worked angles and their targets come from the expert's skeletons: only the user is
    // tracked, as in the kiosk (loop/repetition_stage.hpp).
    auto expert =
        perform(e, false, expertPerson, 2, 1, false, keepDir, g.exercise + "-skeletons-expert");
    if (!expert) return std::unexpected(expert.error());
    auto model = expertRepetitions(expert->skeletons);
    if (!model) return fail(model.error().code, g.exercise + ": " + model.error().message);
    g.expertRepetitions = model->repetitions();
    g.phases = model->phases;
    g.worked = model->worked;
    g.target = model->target;
    for (std::size_t k = 0; k < people; ++k) {
      const PersonVariation v = evaluationPerson(k, people);
      for (bool mistake : {false, true}) {
        // Whole performances of two to four repetitions.
        const double cycles = double(2 + (k + (mistake ? 1 : 0)) % 3);
        char name[96];
        std::snprintf(name, sizeof name, "%s-%s-person%zu-of%zu-%s", g.exercise.c_str(),
                      source.c_str(), k + 2, people, mistake ? "mistaken" : "correct");
        auto performed =
            perform(e, mistake, v, cycles, (k + 2) * 7 + (mistake ? 1 : 0), depth, keepDir, name);
        if (!performed) return std::unexpected(performed.error());
        const VirtualRecording& rec = *performed;
        if (!rec.calibrated) ++g.uncalibrated;
        auto counted = countRepetitions(*model, rec.skeletons);
        if (!counted) return fail(counted.error().code, g.exercise + ": " + counted.error().message);
        VirtualRepCheck c;
        char who[96];
        std::snprintf(who, sizeof who, "person %zu (%.2f m, tempo %.2f)", k + 2,
                      double(v.shape.stature), double(v.tempo));
        c.who = who;
        c.mistaken = mistake;
        c.truth = rec.truth.repetitions.size();
        c.counted = counted->count;
        c.expertCount = counted->expertCount;
        c.ranged = counted->repetitions.size();
        c.worstError.fill(std::nanf(""));
        c.meanError.fill(std::nanf(""));
        // Only a count whose every repetition has a range is compared, repetition by
        // repetition (a count the person's own motion made has a range for each whole
        // repetition it matched, not for those it spanned: repetitions.hpp).
        if (c.truth == c.counted && c.truth > 0 && counted->repetitions.size() == c.truth) {
          for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
            float worst = 0, sum = 0;
            for (std::size_t r = 0; r < c.truth; ++r) {
              const float d = counted->repetitions[r].range[a] - rec.truth.repetitions[r].range[a];
              worst = std::max(worst, std::fabs(d));
              sum += d;
            }
            c.worstError[a] = worst;
            c.meanError[a] = sum / float(c.truth);
          }
        }
        g.checks.push_back(c);
      }
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

Result<std::vector<SequenceCount>> evaluateRepeatedRecordings(const std::string& dir,
                                                              std::size_t maxRepetitions) {
  std::map<std::string, std::vector<Skeleton>> cache;
  auto load = [&](const fs::path& p) -> Result<const std::vector<Skeleton>*> {
    auto it = cache.find(p.string());
    if (it == cache.end()) {
      auto r = io::loadRecording(p.string(), SkeletonFormat::KinectV1Text);
      if (!r) return std::unexpected(r.error());
      it = cache.emplace(p.string(), std::move(*r)).first;
    }
    return &it->second;
  };
  auto fileOf = [&](int m, bool correct, int subject, int take) {
    char name[64];
    std::snprintf(name, sizeof name, "m%02d/%s/m%02d_s%02d_e%02d.txt", m,
                  correct ? "correct" : "incorrect", m, subject, take);
    return fs::path(dir) / name;
  };
  std::vector<SequenceCount> out;
  for (int m = 1; m <= 99; ++m) {
    char movement[16];
    std::snprintf(movement, sizeof movement, "m%02d", m);
    if (!fs::is_directory(fs::path(dir) / movement)) continue;
    for (int subject = 1; subject <= 99; ++subject) {
      if (!fs::exists(fileOf(m, true, subject, 1))) continue;
      // One repetition of another person as the expert: of their correct takes, the one of the
      // median length (a take cut short or drawn out is not what an expert records).
      const int expertSubject = subject == 1 ? 2 : 1;
      std::vector<std::pair<std::size_t, int>> takes;
      for (int take = 1; fs::exists(fileOf(m, true, expertSubject, take)); ++take) {
        auto f = load(fileOf(m, true, expertSubject, take));
        if (!f) return std::unexpected(f.error());
        takes.emplace_back((*f)->size(), take);
      }
      if (takes.empty()) continue;
      std::ranges::sort(takes);
      auto expertFrames = load(fileOf(m, true, expertSubject, takes[(takes.size() - 1) / 2].second));
      if (!expertFrames) return std::unexpected(expertFrames.error());
      auto model = expertRepetitions(**expertFrames);
      if (!model) return fail(model.error().code, std::string(movement) + ": " + model.error().message);
      for (bool correct : {true, false}) {
        for (int offset : {0, 4}) {
          for (std::size_t k = 1; k <= maxRepetitions; ++k) {
            std::vector<Skeleton> played;
            bool complete = true;
            for (std::size_t i = 0; i < k && complete; ++i) {
              const fs::path p = fileOf(m, correct, subject, offset + 1 + int(i));
              if (!fs::exists(p)) {
                complete = false;
                break;
              }
              auto f = load(p);
              if (!f) return std::unexpected(f.error());
              played.insert(played.end(), (*f)->begin(), (*f)->end());
            }
            if (!complete) continue;
            for (std::size_t t = 0; t < played.size(); ++t)
              played[t].timestampUs = std::int64_t(t) * kRoutineFramePeriodUs;
            auto counted = countRepetitions(*model, played);
            if (!counted) return std::unexpected(counted.error());
            out.push_back({movement, subject, correct, k, counted->count, counted->live.back(),
                           offset + 1, counted->expertCount, counted->halves, counted->own});
          }
        }
      }
    }
  }
  return out;
}

}  // namespace tandem::eval
