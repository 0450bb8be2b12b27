// Body tracking of one 640x480 depth frame (SPEC §11 budget: under 5 ms per sensor frame on one
// core): segmentation, the articulated fit and the tracking states. The frames are rendered
// beforehand (the virtual Kinect doing every exercise, three people, one facing the sensor and
// two turned), so only the tracker is timed; the tracker runs on them in order, as on a live
// stream. Reports the median (the benchmark's time) and the 99th percentile of single frames.
// Run from a Release build: build/release/tests/bench/bench_tracking

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "core/tracking/body_tracker.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace {

using namespace tandem;
using namespace tandem::virt;

struct Frames {
  std::vector<std::vector<std::uint16_t>> depth;
  std::vector<Vec3> gravity;
};

const Frames& frames() {
  static const Frames f = [] {
    Frames out;
    const float facing[] = {0.0f, 30.0f, -40.0f};
    const float stature[] = {1.58f, 1.76f, 1.92f};
    for (std::size_t p = 0; p < 3; ++p) {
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
        for (std::uint64_t i = 0; i < 120; i += 2) {  // 4 s of each, every other frame
          k.renderFrame(i);
          out.depth.emplace_back(k.renderer().millimetres().begin(),
                                 k.renderer().millimetres().end());
          out.gravity.push_back(*k.gravity());
        }
      }
    }
    return out;
  }();
  return f;
}

void BM_TrackFrame(benchmark::State& state) {
  const Frames& f = frames();
  tracking::TrackerConfig config;
  config.intrinsics = kinectV1Intrinsics();
  auto tracker = tracking::BodyTracker::create(config);
  std::vector<double> times;
  times.reserve(1 << 16);
  std::size_t k = 0;
  for (auto _ : state) {
    const DepthFrameView v{f.depth[k], config.intrinsics, 0, 0};
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(tracker->track(v, f.gravity[k]));
    const auto t1 = std::chrono::steady_clock::now();
    if (times.size() < times.capacity())
      times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    k = (k + 1) % f.depth.size();
  }
  auto pct = [&](double q) {
    auto it =
        times.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(times.size() - 1));
    std::nth_element(times.begin(), it, times.end());
    return *it;
  };
  state.counters["p50_ms"] = pct(0.5);
  state.counters["p99_ms"] = pct(0.99);
  state.SetLabel("640x480, virtual Kinect, 6 exercises x 3 people");
}
BENCHMARK(BM_TrackFrame)->Unit(benchmark::kMillisecond)->MinTime(3.0);

}  // namespace
