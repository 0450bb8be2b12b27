// The loop's side of the spoken cues (firmware/src/loop/speech_stage.hpp), per drawn session
// frame. Budget (SPEC §11): under 10 us, against the frame's 33 ms: the loop compares the
// screen's cue with the last one said (tens of nanoseconds) and, when it is new (every few
// seconds), copies it into the speaker's fixed ring and wakes its thread through a futex (a few
// microseconds), which synthesises meanwhile, off the loop.
//   BM_SpeechSameCue: the cue on the screen was said already (nearly every frame).
//   BM_SpeechNewCue: a new cue every frame; the speaker's thread, synthesising meanwhile, soon
//   leaves its ring full, so this is mostly the refusal (a full ring: the cue is dropped and
//   counted), the worst a flood of cues can cost the loop.

#include <benchmark/benchmark.h>

#include "loop/clock.hpp"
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

}  // namespace
}  // namespace tandem
