// Spoken cues through the frame loop: with a speaker attached the loop still allocates nothing
// per frame while it says cues; `tandem demo --mistake --audio-out` gives speech for every cue
// and nothing between; a correct performer's track is silent; a long start press silences the
// rest of the session.

#include <gtest/gtest.h>

#include <cmath>

#include "alloc_counter.hpp"
#include "demo/demo_run.hpp"
#include "demo/demo_scene.hpp"
#include "demo/scripted_input.hpp"
#include "display/offscreen_backend.hpp"
#include "loop/frame_loop.hpp"
#include "loop/virtual_routine.hpp"
#include "run_command.hpp"
#include "speech/speech_track.hpp"

namespace tandem::speech {
namespace {

constexpr std::int64_t kS = 1'000'000;

double rms(std::span<const std::int16_t> s) {
  if (s.empty()) return 0;
  double sum = 0;
  for (std::int16_t v : s) sum += static_cast<double>(v) * v;
  return std::sqrt(sum / static_cast<double>(s.size()));
}

// Shows nothing (the renderer's allocations are Mesa's and measured elsewhere): the loop's own
// work is what is counted.
class NoScreen final : public loop::ScreenSink {
 public:
  bool busy() const noexcept override { return false; }
  int completionFd() const noexcept override { return -1; }
  bool show(const display::Screen&) noexcept override { return true; }
  bool onCompletion() noexcept override { return true; }
  std::uint64_t failures() const noexcept override { return 0; }
};

const SpeechEngine& engine() {
  static const SpeechEngine e = [] {
    auto r = SpeechEngine::open({});
    if (!r) std::abort();
    return *r;
  }();
  return e;
}

struct SpeakingLoop {
  loop::SimulatedClock clock;
  std::unique_ptr<demo::Scene> scene;
  std::vector<Routine> routines;
  NoScreen screen;
  demo::ScriptedInput script;
  loop::InputPort* inputs[1] = {&script};
  std::unique_ptr<SpeechTrack> track;
  std::unique_ptr<Speaker> speaker;
  std::unique_ptr<loop::FrameLoop> fl;

  void make(const std::string& wavPath) {
    demo::SceneOptions so;
    so.intrinsics = demo::halfResolution(virt::kinectV1Intrinsics());
    so.mistake = true;
    auto s = demo::Scene::create(clock, so);
    ASSERT_TRUE(s) << s.error().message;
    scene = std::move(*s);
    auto routine = loop::virtualRoutine(virt::Exercise::BarCurl, 14.0, so.intrinsics);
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
  ASSERT_NO_FATAL_FAILURE(rig.make(test::scratchDir("speech-loop") + "/alloc.wav"));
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
  ASSERT_NO_FATAL_FAILURE(rig.make(test::scratchDir("speech-loop") + "/mute.wav"));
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

bool haveEgl() {
  static const bool ok = display::OffscreenBackend::create({64, 64}).has_value();
  return ok;
}

demo::DemoOptions quick(bool mistake, const std::string& wav) {
  demo::DemoOptions o;
  o.exercise = virt::Exercise::BarCurl;
  o.mistake = mistake;
  o.person = 3;
  o.fast = true;
  o.offscreenOnly = true;
  o.size = {320, 180};
  o.everyNth = 0;
  o.sensorIntrinsics = demo::halfResolution(virt::kinectV1Intrinsics());
  o.resultHoldS = 0.2;
  o.audioOut = wav;
  return o;
}

TEST(SpeechDemo, TheMistakesTrackHasSpeechForEveryCueAndSilenceBetween) {
  if (!haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  const std::string path = test::scratchDir("speech-demo") + "/mistake.wav";
  auto r = demo::runDemoSession(quick(true, path), nullptr);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_TRUE(r->completed);
  auto w = readWav(path);
  ASSERT_TRUE(w) << w.error().message;
  const double sessionS = static_cast<double>(r->sessionEndUs - r->sessionStartUs) * 1e-6;
  EXPECT_NEAR(static_cast<double>(w->samples.size()) / w->sampleRate, sessionS, 0.01)
      << "the track is the session's timeline";
  ASSERT_GE(r->spokenCues.size(), 1u) << "the mistake was not cued";
  std::vector<bool> speech(w->samples.size(), false);
  for (const CueRecord& c : r->spokenCues) {
    ASSERT_EQ(c.fate, CueFate::Spoken) << c.cue.words() << ": " << cueFateName(c.fate);
    EXPECT_EQ(c.startUs, c.cue.atUs) << "the box had nothing else to say then";
    const auto at = [&](std::int64_t us) {
      return std::min(w->samples.size(),
                      static_cast<std::size_t>(std::llround(
                          static_cast<double>(us - r->sessionStartUs) * 1e-6 * w->sampleRate)));
    };
    const std::size_t from = at(c.startUs), to = at(c.endUs);
    ASSERT_LT(from, to);
    // About a second and a half of speech: its words, loud enough to hear.
    EXPECT_GT(static_cast<double>(to - from) / w->sampleRate, 0.8) << c.cue.words();
    EXPECT_GT(rms(std::span(w->samples).subspan(from, to - from)), 1000.0) << c.cue.words();
    for (std::size_t i = from; i < to; ++i) speech[i] = true;
  }
  std::size_t between = 0;
  for (std::size_t i = 0; i < speech.size(); ++i)
    between += !speech[i] && w->samples[i] != 0 ? 1 : 0;
  EXPECT_EQ(between, 0u) << "samples of sound between the cues";
}

TEST(SpeechDemo, ACorrectPerformersTrackIsSilent) {
  if (!haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  const std::string path = test::scratchDir("speech-demo") + "/correct.wav";
  auto r = demo::runDemoSession(quick(false, path), nullptr);
  ASSERT_TRUE(r) << r.error().message;
  auto w = readWav(path);
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_TRUE(r->spokenCues.empty()) << r->spokenCues.front().cue.words();
  EXPECT_GT(w->samples.size(), static_cast<std::size_t>(5 * w->sampleRate));
  EXPECT_EQ(rms(w->samples), 0.0);
}

TEST(SpeechDemo, TheCommandWritesTheTrackAndListsTheCues) {
  if (!haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  const std::string dir = test::scratchDir("speech-demo-command");
  const auto r = test::runTandem("demo --fast --offscreen --mistake --size 320x180 --every 10000 --out " +
                                 dir + " --audio-out " + dir + "/track.wav");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"speech\":{\"audio_out\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"fate\":\"spoken\""), std::string::npos) << r.out;
  auto w = readWav(dir + "/track.wav");
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_GT(rms(w->samples), 0.0);
}

}  // namespace
}  // namespace tandem::speech
