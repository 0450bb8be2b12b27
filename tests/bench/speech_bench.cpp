// The loop's side of the spoken cues (firmware/src/loop/speech_stage.hpp), per drawn session
// frame. Budget (SPEC §11): under 10 us, against the frame's 33 ms: the loop compares the
// screen's cue with the last one said (tens of nanoseconds) and, when it is new (every few
// seconds), copies it into the speaker's fixed ring and wakes its thread through a futex (a few
// microseconds), which synthesises meanwhile, off the loop.
//   BM_SpeechSameCue: the cue on the screen was said already (nearly every frame).
//   BM_SpeechNewCue: a new cue every frame; the speaker's thread, synthesising meanwhile, soon
//   leaves its ring full, so this is mostly the refusal (a full ring: the cue is dropped and
//   counted), the worst a flood of cues can cost the loop.
//   BM_SessionFrame: the whole loop's frame (sensors, voting, grading, coaching, the screen's
//   state, the speech stage) in a bar curl with its mistake, which is cued, without a speaker
//   (0) and with one writing a track (1). The CPU column is the loop thread's own work per frame
//   (the synthesis runs on the speaker's thread): it stays the same with the voice on. The wall
//   time, its p50/p99 and the loop's latency (sensor frame to shown, over the whole run from
//   idle) include the loop's waits for the virtual sensors' frames and follow the machine's load.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <vector>

#include <benchmark/benchmark.h>

#include "demo/demo_run.hpp"
#include "demo/scripted_input.hpp"
#include "loop/clock.hpp"
#include "loop/frame_loop.hpp"
#include "loop/virtual_routine.hpp"
#include "sources/virtual_scene.hpp"
#include "speech/speech_track.hpp"
#include "loop/speech_stage.hpp"
#include "speech/speaker.hpp"
#include "speech/speech_engine.hpp"

namespace tandem {
namespace {

// Takes utterances and forgets them at once (no device): only the loop's cost is measured.
class NullSink final : public speech::SpeechSink {
 public:
  std::int64_t nextStartUs(std::int64_t nowUs) noexcept override { return nowUs; }
  Result<void> play(std::span<const std::int16_t>, std::int64_t, const std::atomic<bool>&) override {
    return {};
  }
};

struct Rig {
  loop::SteadyClock clock;
  NullSink sink;
  std::optional<speech::SpeechEngine> engine;
  std::unique_ptr<speech::Speaker> speaker;
  loop::SpeechStage stage;
  display::SessionScreen screen;
  Rig() {
    auto e = speech::SpeechEngine::open({});
    if (!e) return;
    engine = std::move(*e);
    speaker = speech::Speaker::start(*engine, sink, clock, 100, nullptr);
    stage.configure(speaker.get());
    screen.cue.reserve(64);
  }
};

void BM_SpeechSameCue(benchmark::State& state) {
  Rig rig;
  if (!rig.speaker) return state.SkipWithError("espeak-ng has no voice data here");
  rig.screen.cue = "Keep your left upper arm at your side";
  std::int64_t t = 0;
  for (auto _ : state) {
    rig.stage.onSessionFrame(rig.screen, false, t);
    t += 33'333;
    if (t > loop::SpeechStage::kRepeatUs / 2) t = 0;  // never due for a reminder
  }
}
BENCHMARK(BM_SpeechSameCue);

void BM_SpeechNewCue(benchmark::State& state) {
  Rig rig;
  if (!rig.speaker) return state.SkipWithError("espeak-ng has no voice data here");
  display::SessionScreen screens[2];
  screens[0].cue = "Keep your left upper arm at your side";
  screens[1].cue = "Keep your right upper arm at your side";
  std::size_t i = 0;
  std::int64_t t = 0;
  for (auto _ : state) rig.stage.onSessionFrame(screens[i++ % 2], false, t += 33'333);
  state.counters["said"] = static_cast<double>(rig.stage.cuesSaid());
}
BENCHMARK(BM_SpeechNewCue);

// Shows nothing: the loop's own work is what is timed (the renderer has bench_display).
class NoScreen final : public loop::ScreenSink {
 public:
  bool busy() const noexcept override { return false; }
  int completionFd() const noexcept override { return -1; }
  bool show(const display::Screen&) noexcept override { return true; }
  bool onCompletion() noexcept override { return true; }
  std::uint64_t failures() const noexcept override { return 0; }
};

void BM_SessionFrame(benchmark::State& state) {
  constexpr std::int64_t kS = 1'000'000;
  const bool speaking = state.range(0) != 0;
  loop::SimulatedClock clock;
  sources::SceneOptions so;
  so.intrinsics = demo::halfResolution(virt::kinectV1Intrinsics());
  so.mistake = true;
  auto scene = sources::Scene::create(clock, so);
  if (!scene) return state.SkipWithError(scene.error().message.c_str());
  std::vector<Routine> routines;
  auto routine = loop::virtualRoutine(virt::Exercise::BarCurl, 30.0, so.intrinsics);
  if (!routine) return state.SkipWithError(routine.error().message.c_str());
  routines.push_back(std::move(*routine));
  std::optional<speech::SpeechEngine> engine;
  std::unique_ptr<speech::SpeechTrack> track;
  std::unique_ptr<speech::Speaker> speaker;
  if (speaking) {
    auto e = speech::SpeechEngine::open({});
    if (!e) return state.SkipWithError("espeak-ng has no voice data here");
    engine = std::move(*e);
    const auto wav = std::filesystem::temp_directory_path() / "tandem-bench-speech.wav";
    auto w = speech::WavWriter::create(wav.string(), engine->sampleRate());
    if (!w) return state.SkipWithError(w.error().message.c_str());
    track = std::make_unique<speech::SpeechTrack>(std::move(*w));
    speaker = speech::Speaker::start(*engine, *track, clock, 100, nullptr);
  }
  NoScreen screen;
  demo::ScriptedInput script;
  loop::InputPort* inputs[1] = {&script};
  script.add(kS / 2, kiosk::Button::Start);
  loop::LoopPorts ports;
  ports.sources = (*scene)->sources();
  ports.screen = &screen;
  ports.inputs = inputs;
  ports.speech = speaker.get();
  auto fl = loop::FrameLoop::create(clock, ports, routines, {});
  if (!fl || !(*fl)->start()) return state.SkipWithError("the loop did not start");
  loop::FrameLoop& loop = **fl;
  while (loop.kiosk().state() != kiosk::State::Session && clock.nowUs() < 30 * kS) loop.step();
  if (loop.kiosk().state() != kiosk::State::Session) return state.SkipWithError("no session");
  if (track) track->setOrigin(clock.nowUs());
  (*scene)->person().begin(static_cast<double>(clock.nowUs()) * 1e-6);
  for (int i = 0; i < 60; ++i) loop.step();  // past the session's first second
  std::vector<double> frames;
  frames.reserve(static_cast<std::size_t>(state.max_iterations));
  const std::uint64_t said0 = loop.speech().cuesSaid();
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    loop.step();
    frames.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  const auto at = [&](double q) {
    auto k = frames.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(frames.size() - 1));
    std::nth_element(frames.begin(), k, frames.end());
    return *k;
  };
  state.counters["p50_us"] = at(0.50);
  state.counters["p99_us"] = at(0.99);
  state.counters["latency_p50_us"] = loop.timings().latency.quantile(0.50);
  state.counters["latency_p99_us"] = loop.timings().latency.quantile(0.99);
  state.counters["cues_said"] = static_cast<double>(loop.speech().cuesSaid() - said0);
  state.SetLabel(speaking ? "speaker on" : "no speaker");
  loop.stop();
  if (speaker) speaker->finish();
}
// A fixed count of frames, all inside the 30 s session (the warm-up and countdown before it).
BENCHMARK(BM_SessionFrame)->Arg(0)->Arg(1)->Iterations(600)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tandem
