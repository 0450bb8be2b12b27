// Per-frame cost of voting, incremental DTW and limb scores (SPEC §11):
//   voting (2 sensors) + IDTW (20 joints, M = 5,400, full width) + limb scores: well under
//   100 us per frame, p99 included; with a window of 121 frames: under 20 us. One core.
// Each frame-loop benchmark also reports the 99th percentile of single-frame times (p99_us).
// BM_CloseSession is the end of a session (the closed costs, once).
// BM_PaperRecomputedFrame is the paper's own per-frame method as its 3-4 ms figure implies: the
// whole DTW matrix of every joint recomputed from the first user frame at every frame; it
// reports the ratio to the product's frame (vote + incremental grading) at the same point of the
// same session (speedup). BM_FixedWorkFrame measures the machine's own jitter on a frame of
// fixed work of about the same length, against which the p99 figures are read.

#include <algorithm>
#include <chrono>
#include <limits>
#include <random>
#include <span>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/grading.hpp"
#include "core/voting.hpp"
#include "synthetic_person.hpp"

namespace tandem {
namespace {

constexpr std::size_t kExpertFrames = 5400;  // a three-minute routine at 30 Hz

struct Fixture {
  std::vector<JointDirections> expert;
  std::vector<Skeleton> userA, userB;  // two sensors' views, with noise
  LimbLengths lengths{};
  BodyFrame frame;

  Fixture() {
    expert = *recordingFeatures(test::perform(test::marching, kExpertFrames));
    const auto user = test::perform(test::marching, 900, 1.62f);
    std::mt19937 rng(1);
    std::normal_distribution<float> noise(0, 0.01f);
    for (const Skeleton& s : user) {
      Skeleton a = s, b = s;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        a.position[j] += Vec3(noise(rng), noise(rng), noise(rng));
        b.position[j] += Vec3(noise(rng), noise(rng), noise(rng));
      }
      b.state[index(Joint::WristLeft)] = TrackingState::Inferred;
      userA.push_back(a);
      userB.push_back(b);
    }
    for (std::size_t j = 1; j < kJointCount; ++j) {
      lengths[j] = (user[0][j] - user[0][static_cast<std::size_t>(parentOf(j))]).norm();
    }
    frame = *bodyFrameOfRecording(user);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// Single-frame times, for the percentile.
class FrameTimes {
 public:
  FrameTimes() { samples_.reserve(1 << 20); }
  template <class F>
  void time(F&& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    if (samples_.size() < samples_.capacity()) {
      samples_.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
  }
  double percentile(double q) {
    if (samples_.empty()) return 0;
    auto k = samples_.begin() + static_cast<std::ptrdiff_t>(q * double(samples_.size() - 1));
    std::nth_element(samples_.begin(), k, samples_.end());
    return *k;
  }

 private:
  std::vector<double> samples_;
};

void BM_Voting2Sensors(benchmark::State& state) {
  const Fixture& f = fixture();
  VotingSolver v;
  VotingOptions o;
  o.solve = state.range(0) ? VotingSolve::Sqp : VotingSolve::ClosedForm;
  v.configure(2, f.lengths, o);
  std::size_t k = 0;
  for (auto _ : state) {
    const Skeleton s[2] = {f.userA[k], f.userB[k]};
    benchmark::DoNotOptimize(v.vote(s));
    k = (k + 1) % f.userA.size();
  }
  state.SetLabel(state.range(0) ? "SQP" : "closed form");
}
BENCHMARK(BM_Voting2Sensors)->Arg(0)->Arg(1);

void BM_IdtwPush(benchmark::State& state) {
  const Fixture& f = fixture();
  IdtwBank bank;
  (void)bank.configure(kExpertFrames, static_cast<std::size_t>(state.range(0)));
  (void)bank.setExpert(f.expert);
  std::vector<JointDirections> user(f.userA.size());
  Skeleton body;
  for (std::size_t k = 0; k < user.size(); ++k) {
    toBodyFrame(f.userA[k], f.frame, body);
    jointDirections(body, user[k]);
  }
  std::size_t k = 0;
  for (auto _ : state) {
    bank.push(user[k]);
    benchmark::DoNotOptimize(bank.costs());
    k = (k + 1) % user.size();
  }
  state.SetLabel(state.range(0) ? "window " + std::to_string(state.range(0)) : "full width");
  state.counters["cells/s"] = benchmark::Counter(
      double(state.iterations()) * double(state.range(0) ? state.range(0) : kExpertFrames) * 19,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IdtwPush)->Arg(0)->Arg(121);

void BM_LimbScores(benchmark::State& state) {
  JointCosts d{};
  for (std::size_t i = 1; i < kJointCount; ++i) d[i] = 0.01f * float(i);
  const Sensitivity nu = defaultSensitivity();
  LimbScores z{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(d);
    limbScores(d, nu, z);
    benchmark::DoNotOptimize(z);
  }
}
BENCHMARK(BM_LimbScores);

// The start of a session: the expert's features into the bank, the range tolerance and the holds
// the live colours look past (grading.hpp). The hold search is longest on a routine that stands
// still (every feature held up to kLongestHoldFrames): Arg(1), the routine's first frame repeated.
void BM_SetRoutine(benchmark::State& state) {
  const Fixture& f = fixture();
  std::vector<JointDirections> expert = f.expert;
  if (state.range(0) == 1) std::fill(expert.begin(), expert.end(), f.expert.front());
  Grader grader;
  (void)grader.configure(kExpertFrames, 0);
  for (auto _ : state) {
    benchmark::DoNotOptimize(grader.setRoutine(expert, defaultSensitivity()));
  }
  state.SetLabel(state.range(0) ? "5,400 frames standing still" : "5,400 frames of the routine");
}
BENCHMARK(BM_SetRoutine)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The end of a session: the closed costs, with the replay of the session's columns that grades
// each moved limb over its movement (grading.hpp, idtw.hpp): O(N W), once per session, at the
// step from the coached session to the result screen. A whole routine performed (N = 5,400
// user frames against M = 5,400), at full width and with the band.
void BM_CloseSession(benchmark::State& state) {
  const Fixture& f = fixture();
  Grader grader;
  (void)grader.configure(kExpertFrames, static_cast<std::size_t>(state.range(0)));
  (void)grader.setRoutine(f.expert, defaultSensitivity());
  Skeleton body;
  for (std::size_t k = 0; k < kExpertFrames; ++k) {
    toBodyFrame(f.userA[k % f.userA.size()], f.frame, body);
    grader.push(body);
  }
  for (auto _ : state) benchmark::DoNotOptimize(grader.closedJointCosts());
  state.SetLabel((state.range(0) ? "window " + std::to_string(state.range(0)) : "full width") +
                 ", 5,400 user frames");
}
BENCHMARK(BM_CloseSession)->Arg(0)->Arg(121)->Unit(benchmark::kMillisecond);

// The three together, as the frame loop runs them: vote, body frame, features, IDTW, scores.
void BM_VoteAndGradeFrame(benchmark::State& state) {
  const Fixture& f = fixture();
  VotingSolver v;
  v.configure(2, f.lengths);
  Grader grader;
  (void)grader.configure(kExpertFrames, static_cast<std::size_t>(state.range(0)));
  (void)grader.setRoutine(f.expert, defaultSensitivity());
  FrameTimes times;
  Skeleton body;
  std::size_t k = 0;
  for (auto _ : state) {
    times.time([&] {
      const Skeleton s[2] = {f.userA[k], f.userB[k]};
      toBodyFrame(v.vote(s), f.frame, body);
      grader.push(body);
      benchmark::DoNotOptimize(grader.liveScores());
    });
    k = (k + 1) % f.userA.size();
  }
  state.SetLabel(state.range(0) ? "window " + std::to_string(state.range(0)) : "full width");
  state.counters["p50_us"] = times.percentile(0.50);
  state.counters["p99_us"] = times.percentile(0.99);
}
BENCHMARK(BM_VoteAndGradeFrame)->Arg(0)->Arg(121);

// The paper's grading of one frame: user frames 1..N (here N = range(0), the session so far)
// against the whole expert, every joint's open-end DTW from scratch (eq. 5), one column at a time
// (the matrix is recomputed, its columns not kept).
float paperRecompute(std::span<const JointDirections> user, std::span<const JointDirections> expert,
                     std::vector<float>& column) {
  const std::size_t m = expert.size();
  float total = 0;
  for (std::size_t i = 1; i < kJointCount; ++i) {
    std::fill(column.begin(), column.end(), std::numeric_limits<float>::infinity());
    float best = 0;
    for (std::size_t a = 0; a < user.size(); ++a) {
      float diag = a == 0 ? 0.0f : std::numeric_limits<float>::infinity();
      float left = std::numeric_limits<float>::infinity();
      best = std::numeric_limits<float>::infinity();
      for (std::size_t b = 0; b < m; ++b) {
        const float c = (user[a][i] - expert[b][i]).norm();
        const float up = column[b];
        const float g = c + std::min(std::min(up, diag), left);
        diag = up;
        left = g;
        column[b] = g;
        best = std::min(best, g);
      }
    }
    total += best / float(user.size());
  }
  return total;
}

void BM_PaperRecomputedFrame(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<JointDirections> user(n);
  Skeleton body;
  for (std::size_t k = 0; k < n; ++k) {
    toBodyFrame(f.userA[k % f.userA.size()], f.frame, body);
    jointDirections(body, user[k]);
  }
  const auto paperExpert =
      *recordingFeatures(test::perform(test::marching, kExpertFrames), GradingMethod::Paper);
  std::vector<float> column(kExpertFrames);
  FrameTimes paper;
  for (auto _ : state) {
    paper.time([&] { benchmark::DoNotOptimize(paperRecompute(user, paperExpert, column)); });
  }
  // The product's frame at the same point: n frames into the session, full width.
  VotingSolver v;
  v.configure(2, f.lengths);
  Grader grader;
  (void)grader.configure(kExpertFrames, 0);
  (void)grader.setRoutine(f.expert, defaultSensitivity());
  FrameTimes product;
  for (std::size_t k = 0; k < n + 200; ++k) {
    const std::size_t j = k % f.userA.size();
    const Skeleton s[2] = {f.userA[j], f.userB[j]};
    auto step = [&] {
      toBodyFrame(v.vote(s), f.frame, body);
      grader.push(body);
      benchmark::DoNotOptimize(grader.liveScores());
    };
    if (k < n)
      step();
    else
      product.time(step);
  }
  state.counters["paper_ms"] = paper.percentile(0.5) / 1000.0;
  state.counters["product_us"] = product.percentile(0.5);
  state.counters["speedup"] = paper.percentile(0.5) / product.percentile(0.5);
  state.SetLabel("user " + std::to_string(n) + " frames into a " + std::to_string(kExpertFrames) +
                 "-frame routine, full width");
}
BENCHMARK(BM_PaperRecomputedFrame)->Arg(300)->Unit(benchmark::kMillisecond)->Iterations(5);

// The machine's own jitter, to read the frame's p99 against: a frame of fixed work (a chain of
// dependent multiply-adds, no memory, no branches that depend on data) whose length is set
// (range(0), in multiply-adds) near the full-width frame's p50. Its p99 above its p50 is what
// preemption, interrupts and a virtual machine's host add to any frame of that length here.
void BM_FixedWorkFrame(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  FrameTimes times;
  double x = 1.0;
  for (auto _ : state) {
    times.time([&] {
      for (int i = 0; i < n; ++i) {
        x = x * 1.0000001 + 1e-9;
        benchmark::DoNotOptimize(x);
      }
    });
  }
  state.counters["p50_us"] = times.percentile(0.50);
  state.counters["p99_us"] = times.percentile(0.99);
  state.SetLabel("fixed work, the machine's jitter");
}
BENCHMARK(BM_FixedWorkFrame)->Arg(13500);

}  // namespace
}  // namespace tandem
