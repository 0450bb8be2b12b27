// The end of a session's repetition count (core/own_repetitions.hpp): the person's own period
// and repetitions over a three-minute session (5,400 frames at 30 Hz) of 3 s swings, once per
// session on the loop, when the session screen gives way to the result. Budget: under 100 ms on
// one core (a few frames' time, once).

#include <cmath>
#include <numbers>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/own_repetitions.hpp"

namespace tandem {
namespace {

void BM_OwnRepeats(benchmark::State& state) {
  const auto frames = static_cast<std::size_t>(state.range(0));
  std::vector<JointDirections> poses(frames, zeroJoints());
  for (std::size_t t = 0; t < frames; ++t) {
    const double angle = 0.5 * std::numbers::pi * 0.5 * (1 - std::cos(2 * std::numbers::pi * double(t) / 90.0));
    poses[t][index(Joint::WristLeft)] = Vec3(0.0f, -float(std::cos(angle)), -float(std::sin(angle)));
    poses[t][index(Joint::ShoulderLeft)] = Vec3(-1.0f, 0.0f, 0.0f);
  }
  OwnMotion own;
  own.configure(frames);
  for (const JointDirections& p : poses) own.push(p);
  for (auto _ : state) benchmark::DoNotOptimize(own.repeats());
  state.counters["frames"] = double(frames);
}
BENCHMARK(BM_OwnRepeats)->Arg(900)->Arg(5400)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tandem
