// Body tracking of one 640x480 depth frame (SPEC §11 budget: under 5 ms per sensor frame on one
// core): segmentation, the articulated fit and the tracking states. The frames are rendered
// beforehand (the virtual Kinect doing every exercise, three people, one facing the sensor and
// two turned, each seen by a sensor placed for them), so only the tracker is timed; the tracker
// runs on them in order, as on a live stream.
//  - BM_TrackFrame: one tracker per sensor placement, as on the box (a tracker belongs to one
//    sensor that does not move: carrying its background model over to another placement would
//    time a scene of stale background, not a person). Every frame is timed once per repetition.
//    Its counters: the per-frame p50 and p99 over the frames with a person, wall (p50_ms,
//    p99_ms) and this thread's CPU time (cpu_p50_ms, cpu_p99_ms: what the tracker costs, not
//    what other processes on the core cost it), the worst frame, and the share of frames that
//    started from a fresh pose (re-initialisation: the geodesic search, the dearest path).
//  - BM_TrackFirstFrame: a fresh tracker on every 4th frame (no background learned yet, the pose
//    initialised from nothing): the cost of the first frame a person is seen.
// Run from a Release build: taskset -c 1 build/release/tests/bench/bench_tracking

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <vector>

#include "core/tracking/body_tracker.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace {

using namespace tandem;
using namespace tandem::virt;

constexpr std::size_t kPeople = 3;
constexpr std::size_t kFramesPerExercise = 60;  // 4 s of each, every other frame
constexpr std::size_t kFrameCount = kPeople * kExercises.size() * kFramesPerExercise;

struct Frames {
  std::vector<std::vector<std::uint16_t>> depth;
  std::vector<Vec3> gravity;
  std::vector<std::size_t> placement;  // which sensor placement saw the frame
};

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    const float facing[] = {0.0f, 30.0f, -40.0f};
    const float stature[] = {1.58f, 1.76f, 1.92f};
    for (std::size_t p = 0; p < kPeople; ++p) {
      PersonVariation person = PersonVariation::fromSeed(11 + p);
      person.shape.stature = stature[p];
      for (Exercise ex : kExercises) {
        ManualClock clock;
        auto perf = std::make_shared<Performance>(exerciseClip(ex, false), person);
        VirtualRoom room(perf, clock);
        VirtualKinectOptions o;
        const float a = facing[p] * 3.14159265f / 180.0f;
        o.placement.position = Vec3(3.1f * std::sin(a), 1.0f, 3.1f * std::cos(a));
        o.placement.yawDeg = facing[p];
        o.seed = 7 + p;
        VirtualKinect k(room, o);
        for (std::uint64_t i = 0; i < 2 * kFramesPerExercise; i += 2) {
          k.renderFrame(i);
          out.depth.emplace_back(k.renderer().millimetres().begin(),
                                 k.renderer().millimetres().end());
          out.gravity.push_back(*k.gravity());
          out.placement.push_back(p);
        }
      }
    }
    return out;
  }();
  return f;
}

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  auto it = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), it, v.end());
  return *it;
}

void BM_TrackFrame(benchmark::State& state) {
  const Frames& f = frames();
  tracking::TrackerConfig config;
  config.intrinsics = kinectV1Intrinsics();
  auto tracker = tracking::BodyTracker::create(config);
  std::vector<double> wall, cpu;
  wall.reserve(kFrameCount);
  cpu.reserve(kFrameCount);
  std::size_t k = 0, person = 0, fresh = 0, timed = 0;
  double worst = 0;
  for (auto _ : state) {
    if (k == 0 || f.placement[k] != f.placement[k - 1]) {
      state.PauseTiming();
      tracker->reset();  // another sensor: a tracker of its own
      state.ResumeTiming();
    }
    const DepthFrameView v{f.depth[k], config.intrinsics, 0, 0};
    const double c0 = threadCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(tracker->track(v, f.gravity[k]));
    const auto t1 = std::chrono::steady_clock::now();
    const double c1 = threadCpuMs();
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    ++timed;
    worst = std::max(worst, ms);
    if (tracker->diagnostics().personFound && wall.size() < wall.capacity()) {
      wall.push_back(ms);
      cpu.push_back(c1 - c0);
      ++person;
    }
    fresh += tracker->diagnostics().reinitialised;
    k = (k + 1) % f.depth.size();
  }
  state.counters["p50_ms"] = percentile(wall, 0.5);
  state.counters["p99_ms"] = percentile(wall, 0.99);
  state.counters["cpu_p50_ms"] = percentile(cpu, 0.5);
  state.counters["cpu_p99_ms"] = percentile(cpu, 0.99);
  state.counters["max_ms"] = worst;
  state.counters["person"] = static_cast<double>(person) / static_cast<double>(timed);
  state.counters["reinit"] = static_cast<double>(fresh) / static_cast<double>(timed);
  state.SetLabel("640x480, virtual Kinect, 6 exercises x 3 people");
}
BENCHMARK(BM_TrackFrame)->Unit(benchmark::kMillisecond)->Iterations(kFrameCount);

void BM_TrackFirstFrame(benchmark::State& state) {
  const Frames& f = frames();
  tracking::TrackerConfig config;
  config.intrinsics = kinectV1Intrinsics();
  auto tracker = tracking::BodyTracker::create(config);
  std::vector<double> wall;
  wall.reserve(kFrameCount);
  std::size_t k = 0;
  for (auto _ : state) {
    state.PauseTiming();
    tracker->reset();
    state.ResumeTiming();
    const DepthFrameView v{f.depth[k], config.intrinsics, 0, 0};
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(tracker->track(v, f.gravity[k]));
    const auto t1 = std::chrono::steady_clock::now();
    wall.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    k = (k + 4) % f.depth.size();
  }
  state.counters["p50_ms"] = percentile(wall, 0.5);
  state.counters["p99_ms"] = percentile(wall, 0.99);
  state.SetLabel("640x480, a fresh tracker each frame");
}
BENCHMARK(BM_TrackFirstFrame)->Unit(benchmark::kMillisecond)->Iterations(kFrameCount / 4);

}  // namespace
