// Spoken cues through the frame loop: with a speaker attached the loop still allocates nothing
// per frame while it says cues; a long start press silences the rest of the session.

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "demo/scripted_input.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "loop/virtual_routine.hpp"
#include "run_command.hpp"
#include "speech_engine.hpp"
#include "speech/speaker.hpp"
#include "speech/speech_track.hpp"

namespace tandem::speech {
namespace {

constexpr std::int64_t kS = 1'000'000;

const SpeechEngine& engine() { return test::speechEngine(); }

struct SpeakingLoop {
  loop::SimulatedClock clock;
  std::unique_ptr<sources::Scene> scene;
  std::vector<Routine> routines;
  // Shows nothing (the renderer's allocations are Mesa's and measured elsewhere): the loop's own
  // work is what is counted.
  test::InstantScreen screen;
  demo::ScriptedInput script;
  loop::InputPort* inputs[1] = {&script};
  std::unique_ptr<SpeechTrack> track;
  std::unique_ptr<Speaker> speaker;
  std::unique_ptr<loop::FrameLoop> fl;

  void make(const std::string& wavPath) {
    sources::SceneOptions so;
    so.mistake = true;
    auto s = test::demoScene(clock, so);
    ASSERT_TRUE(s) << s.error().message;
    scene = std::move(*s);
    auto routine =
        loop::virtualRoutine(virt::Exercise::BarCurl, 14.0, scene->sources()[0]->intrinsics());
    ASSERT_TRUE(routine) << routine.error().message;
    routines.push_back(std::move(*routine));
    auto wav = WavWriter::create(wavPath, engine().sampleRate());
    ASSERT_TRUE(wav) << wav.error().message;
    track = std::make_unique<SpeechTrack>(std::move(*wav));
    speaker = Speaker::start(engine(), *track, clock, 100, nullptr);
    script.add(kS / 2, kiosk::Button::Start);
    loop::LoopPorts ports;
    ports.sources = scene->sources();
    ports.screen = &screen;
    ports.inputs = inputs;
    ports.speech = speaker.get();
    auto f = loop::FrameLoop::create(clock, ports, routines, {});
    ASSERT_TRUE(f) << f.error().message;
    fl = std::move(*f);
    ASSERT_TRUE(fl->start());
    while (fl->kiosk().state() != kiosk::State::Session && clock.nowUs() < 30 * kS) fl->step();
    ASSERT_EQ(fl->kiosk().state(), kiosk::State::Session);
    track->setOrigin(clock.nowUs());
    scene->person().begin(static_cast<double>(clock.nowUs()) * 1e-6);
  }
};

TEST(SpeechLoop, SteadyStateFramesAllocateNothingWhileCuesAreSaid) {
  if (!test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  SpeakingLoop rig;
  ASSERT_NO_FATAL_FAILURE(rig.make((test::scratchDir("speech-loop") / "alloc.wav").string()));
  for (int i = 0; i < 60; ++i) rig.fl->step();  // warm-up
  const std::uint64_t fused0 = rig.fl->counters().fused;
  const std::uint64_t said0 = rig.fl->speech().cuesSaid();
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    while (rig.fl->counters().fused < fused0 + 300 &&
           rig.fl->kiosk().state() == kiosk::State::Session)
      rig.fl->step();
    allocations = counter.count();
  }
  const std::uint64_t said = rig.fl->speech().cuesSaid() - said0;
  rig.fl->stop();
  rig.speaker->finish();
  EXPECT_GE(rig.fl->counters().fused, fused0 + 300);
  EXPECT_GE(said, 1u) << "the mistake was not cued in the frames counted";
  EXPECT_EQ(rig.speaker->counters().said, rig.fl->speech().cuesSaid());
  EXPECT_EQ(allocations, 0u);
}

TEST(SpeechLoop, ALongStartPressSilencesTheRestOfTheSession) {
  SpeakingLoop rig;
  ASSERT_NO_FATAL_FAILURE(rig.make((test::scratchDir("speech-loop") / "mute.wav").string()));
  const std::int64_t sessionUs = rig.clock.nowUs();
  // Until the first cue has sounded, then a long press.
  while (rig.fl->speech().cuesSaid() == 0 && rig.clock.nowUs() < sessionUs + 10 * kS)
    rig.fl->step();
  ASSERT_EQ(rig.fl->speech().cuesSaid(), 1u);
  const std::int64_t pressUs = rig.clock.nowUs() + 2 * kS;
  rig.script.add(pressUs, kiosk::Button::Start, kiosk::Press::Long);
  bool noticed = false;
  while (rig.fl->kiosk().state() == kiosk::State::Session) {
    rig.fl->step();
    if (const auto* s = std::get_if<display::SessionScreen>(&rig.fl->currentScreen()))
      noticed = noticed || s->notice == "Spoken cues off for this session";
  }
  EXPECT_TRUE(noticed) << "the screen did not say the cues are off";
  rig.fl->stop();
  rig.speaker->finish();
  EXPECT_TRUE(rig.fl->kiosk().speechMuted() || rig.fl->kiosk().state() != kiosk::State::Session);
  for (const CueRecord& c : rig.speaker->history()) {
    if (c.fate == CueFate::Spoken) {
      EXPECT_LT(c.startUs, pressUs) << c.cue.words() << " spoken after the mute";
    }
  }
  EXPECT_EQ(rig.fl->speech().cuesSaid(), rig.speaker->counters().said);
  EXPECT_GE(rig.speaker->counters().spoken, 1u);
}

}  // namespace
}  // namespace tandem::speech
