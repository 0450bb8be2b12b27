// The loop with its voice on (DESIGN.md "Threads": speech synthesis runs off the loop): the
// speech stage enabled and a speaker whose sink renders each utterance into a WAV track and then
// holds it, as a slow sound device would, until the test lets it go. The loop's own checks hold
// with it: no allocation per frame, and the same sensor frames taken over the same time as with
// the voice off, each shown (the loop waits on nothing of the voice: a held utterance does not
// hold a frame back); the synthesis and the sound happen on the speaker's thread, never the
// loop's.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "alloc_counter.hpp"
#include "demo/demo_run.hpp"
#include "demo/scripted_input.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "loop/virtual_routine.hpp"
#include "run_command.hpp"
#include "sources/virtual_scene.hpp"
#include "speech_engine.hpp"
#include "speech/speaker.hpp"
#include "speech/speech_track.hpp"

namespace tandem::speech {
namespace {

constexpr std::int64_t kS = 1'000'000;

const SpeechEngine& engine() { return test::speechEngine(); }

// Renders into the track, then holds the utterance until released (or cut by a mute), and notes
// the thread that handed it over.
class HeldSink final : public SpeechSink {
 public:
  explicit HeldSink(SpeechSink& inner) : inner_(inner) { threads_.reserve(64); }
  std::int64_t nextStartUs(std::int64_t nowUs) noexcept override {
    return inner_.nextStartUs(nowUs);
  }
  Result<void> play(std::span<const std::int16_t> pcm, std::int64_t startUs,
                    const std::atomic<bool>& cut) override {
    auto rendered = inner_.play(pcm, startUs, cut);
    std::unique_lock lock(m_);
    threads_.push_back(std::this_thread::get_id());
    ++playing_;
    // Bounded, so that a loop that waited on its voice makes the test slow and failed, not hung.
    released_.wait_for(lock, std::chrono::seconds(5), [&] { return free_ || cut.load(); });
    --playing_;
    return rendered;
  }
  void release() {
    std::lock_guard lock(m_);
    free_ = true;
    released_.notify_all();
  }
  std::size_t holding() {
    std::lock_guard lock(m_);
    return playing_;
  }
  std::vector<std::thread::id> threads() {
    std::lock_guard lock(m_);
    return threads_;
  }

 private:
  SpeechSink& inner_;
  std::mutex m_;
  std::condition_variable released_;
  bool free_ = false;
  std::size_t playing_ = 0;
  std::vector<std::thread::id> threads_;
};

// The bar curl with its mistake (cued), two virtual sensors at skeleton level, on a simulated
// clock, into its session; with a voice when wavPath is given.
struct Bench {
  loop::SimulatedClock clock;
  std::unique_ptr<sources::Scene> scene;
  std::vector<Routine> routines;
  test::InstantScreen screen;  // the loop's own work is what is counted (Mesa's draw is not)
  demo::ScriptedInput script;
  loop::InputPort* inputs[1] = {&script};
  std::unique_ptr<SpeechTrack> track;
  std::unique_ptr<HeldSink> sink;
  std::unique_ptr<Speaker> speaker;
  std::unique_ptr<loop::FrameLoop> fl;

  void make(const std::string& wavPath) {
    sources::SceneOptions so;
    so.intrinsics = demo::halfResolution(virt::kinectV1Intrinsics());
    so.mistake = true;
    auto s = sources::Scene::create(clock, so);
    ASSERT_TRUE(s) << s.error().message;
    scene = std::move(*s);
    auto routine = loop::virtualRoutine(virt::Exercise::BarCurl, 14.0, so.intrinsics);
    ASSERT_TRUE(routine) << routine.error().message;
    routines.push_back(std::move(*routine));
    loop::LoopPorts ports;
    if (!wavPath.empty()) {
      auto wav = WavWriter::create(wavPath, engine().sampleRate());
      ASSERT_TRUE(wav) << wav.error().message;
      track = std::make_unique<SpeechTrack>(std::move(*wav));
      sink = std::make_unique<HeldSink>(*track);
      speaker = Speaker::start(engine(), *sink, clock, 100, nullptr);
      ports.speech = speaker.get();
    }
    script.add(kS / 2, kiosk::Button::Start);
    ports.sources = scene->sources();
    ports.screen = &screen;
    ports.inputs = inputs;
    auto f = loop::FrameLoop::create(clock, ports, routines, {});
    ASSERT_TRUE(f) << f.error().message;
    fl = std::move(*f);
    ASSERT_TRUE(fl->start());
    while (fl->kiosk().state() != kiosk::State::Session && clock.nowUs() < 30 * kS) fl->step();
    ASSERT_EQ(fl->kiosk().state(), kiosk::State::Session);
    if (track) track->setOrigin(clock.nowUs());
    scene->person().begin(static_cast<double>(clock.nowUs()) * 1e-6);
    for (int i = 0; i < 60; ++i) fl->step();  // warm-up
  }
  void finish() {
    fl->stop();
    if (sink) sink->release();
    if (speaker) speaker->finish();
  }
};

// What the loop did over a stretch of its session.
struct Stretch {
  std::size_t allocations = 0;
  std::uint64_t fused = 0, shown = 0, said = 0;
  // Pairs of sensor frames completed in the stretch: the fewer frames taken of the two sensors,
  // counted from before its first step to after its last. The sensors' frames of the stretch's
  // first instant may already have been paired before it or not yet, and so may its last
  // instant's after it: 300 to 302 pairs in 10 s.
  std::uint64_t pairs = 0;
  std::uint64_t dropped = 0;          // sensor frames replaced before the loop took them
  std::size_t heldWhileStepping = 0;  // steps taken while the sink held an utterance
};

Stretch run(Bench& b, std::int64_t us) {
  Stretch s;
  const std::uint64_t fused0 = b.fl->counters().fused, shown0 = b.fl->counters().shown;
  const std::uint64_t said0 = b.fl->speech().cuesSaid();
  const auto pairsTaken = [&] {
    const auto& taken = b.fl->counters().framesPerSensor;
    return std::min(taken[0], taken[1]);
  };
  const auto droppedBySensors = [&] {
    std::uint64_t d = 0;
    for (FrameSource* source : b.scene->sources()) d += source->counters().dropped;
    return d;
  };
  const std::uint64_t pairs0 = pairsTaken(), dropped0 = droppedBySensors();
  const std::int64_t until = b.clock.nowUs() + us;
  {
    test::AllocationCounter counter;
    while (b.clock.nowUs() < until && b.fl->kiosk().state() == kiosk::State::Session) {
      b.fl->step();
      if (b.sink && b.sink->holding() > 0) ++s.heldWhileStepping;
    }
    s.allocations = counter.count();
  }
  s.fused = b.fl->counters().fused - fused0;
  s.shown = b.fl->counters().shown - shown0;
  s.said = b.fl->speech().cuesSaid() - said0;
  s.pairs = pairsTaken() - pairs0;
  s.dropped = droppedBySensors() - dropped0;
  return s;
}

TEST(SpeechOffLoop, SynthesisAllocatesSoTheLoopsCountWouldCatchItThere) {
  if (!test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  std::vector<std::int16_t> pcm;
  pcm.reserve(static_cast<std::size_t>(engine().sampleRate()) * 8);
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    ASSERT_TRUE(engine().synthesize("Keep your upper arms at your sides", pcm));
    allocations = counter.count();
  }
  EXPECT_GT(pcm.size(), 0u);
  EXPECT_GE(allocations, 1u) << "a synthesis on the loop's thread would go unseen";
}

TEST(SpeechOffLoop, TheLoopKeepsItsFramesAndAllocatesNothingWhileItsVoiceIsHeld) {
  if (!test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  constexpr std::int64_t kStretchUs = 10 * kS;
  Bench quiet;
  ASSERT_NO_FATAL_FAILURE(quiet.make(""));
  const Stretch off = run(quiet, kStretchUs);
  quiet.finish();

  Bench voiced;
  ASSERT_NO_FATAL_FAILURE(
      voiced.make((test::scratchDir("speech-off-loop") / "held.wav").string()));
  const Stretch on = run(voiced, kStretchUs);
  const auto loopThread = std::this_thread::get_id();
  const std::size_t held = voiced.sink->holding();
  voiced.finish();

  EXPECT_EQ(off.allocations, 0u);
  EXPECT_EQ(on.allocations, 0u) << "the loop allocated with its voice on";
  EXPECT_GE(on.said, 1u) << "the mistake was not cued in the stretch";
  EXPECT_EQ(held, 1u) << "no utterance was being held when the stretch ended";
  EXPECT_GE(on.heldWhileStepping, 100u) << "the loop did not go on while its voice was held";
  // Every sensor frame taken, every pair fused and each shown, with the voice as without it; the
  // screens drawn besides (a notice, a worker's result arriving) may differ. The two stretches
  // may each take their first and last instants' frames in or out of them (Stretch::pairs).
  EXPECT_GE(off.fused, 290u);
  EXPECT_EQ(off.dropped, 0u);
  EXPECT_EQ(on.dropped, 0u) << "a sensor frame was replaced before the loop took it";
  EXPECT_EQ(off.fused, off.pairs);
  EXPECT_EQ(on.fused, on.pairs) << "a pair of sensor frames was not fused with the voice on";
  EXPECT_NEAR(static_cast<double>(on.fused), static_cast<double>(off.fused), 2.0);
  EXPECT_GE(off.shown + 1, off.fused);
  EXPECT_GE(on.shown + 1, on.fused) << "a sensor frame was not shown with the voice on";
  const std::vector<std::thread::id> threads = voiced.sink->threads();
  ASSERT_FALSE(threads.empty());
  for (const std::thread::id& t : threads) EXPECT_NE(t, loopThread) << "sounded on the loop";
  EXPECT_EQ(voiced.speaker->counters().said, voiced.fl->speech().cuesSaid());
}

}  // namespace
}  // namespace tandem::speech
