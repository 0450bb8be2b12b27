// The frame loop itself on a simulated clock: zero heap allocations per frame in the steady state
// with two sensors, the watchdog fed only while frames reach the screen, replay sources, pairing,
// depth-level sources through the body tracker, the timing counters.

#include <gtest/gtest.h>

#include <chrono>
#include <fcntl.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <linux/input.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
#include <thread>
#include <utility>
#include <fstream>

#include "alloc_counter.hpp"
#include "core/skeleton_text.hpp"
#include "demo/demo_run.hpp"
#include "sources/virtual_scene.hpp"
#include "demo/scripted_input.hpp"
#include "display/offscreen_backend.hpp"
#include "display/renderer.hpp"
#include "input/button_inputs.hpp"
#include "kiosk_harness.hpp"
#include "loop/button_port.hpp"
#include "loop/frame_loop.hpp"
#include "loop/pairing.hpp"
#include "sources/replay_source.hpp"
#include "loop/virtual_routine.hpp"
#include "store/session_writer.hpp"

namespace tandem::loop {
namespace {

constexpr std::int64_t kS = 1'000'000;

// Lays every screen out with the real renderer (when EGL is there) but leaves out the GL driver's
// draw, whose allocations are Mesa's (tests/display/alloc_test.cpp measures them).
class LayoutOnlyScreen final : public ScreenSink {
 public:
  LayoutOnlyScreen() {
    auto b = display::OffscreenBackend::create({320, 180});
    if (!b) return;
    backend_ = std::move(*b);
    auto r = display::Renderer::create({320, 180});
    if (r) renderer_ = std::move(*r);
  }
  bool busy() const noexcept override { return false; }
  int completionFd() const noexcept override { return -1; }
  bool show(const display::Screen& s) noexcept override {
    if (renderer_) renderer_->record(s, {320, 180});
    ++shown_;
    return true;
  }
  bool onCompletion() noexcept override { return true; }
  std::uint64_t failures() const noexcept override { return 0; }
  bool laysOut() const { return renderer_ != nullptr; }
  std::uint64_t shown_ = 0;

 private:
  std::unique_ptr<display::OffscreenBackend> backend_;
  std::unique_ptr<display::Renderer> renderer_;
};

// A screen whose flips stop completing after `completeFirst` frames (a hung display or driver).
class StallingScreen final : public ScreenSink {
 public:
  explicit StallingScreen(std::uint64_t completeFirst)
      : limit_(completeFirst), fd_(eventfd(0, EFD_NONBLOCK)) {}
  ~StallingScreen() override { close(fd_); }
  bool busy() const noexcept override { return pending_; }
  int completionFd() const noexcept override { return fd_; }
  bool show(const display::Screen&) noexcept override {
    if (++shown_ <= limit_) return true;
    pending_ = true;  // never completes: the fd is never written
    return false;
  }
  bool onCompletion() noexcept override { return false; }
  std::uint64_t failures() const noexcept override { return 0; }

 private:
  std::uint64_t limit_, shown_ = 0;
  int fd_;
  bool pending_ = false;
};

// The loop's bench: on a simulated clock, its sensors (replays "a" and "b" of one recording, or the
// virtual room at half resolution), the screens laid out, optionally a Start press at half a
// second, and the loop built on them. A test sets what else differs in ports and settings first
// (what it lends the ports declared before the bench, which outlive the loop).
struct LoopBench {
  explicit LoopBench(SimulatedClock& c) : clock(c) {}

  SimulatedClock& clock;
  LayoutOnlyScreen screen;
  demo::ScriptedInput script;
  std::vector<InputPort*> inputs;
  std::vector<std::unique_ptr<sources::ReplaySource>> replays;
  std::unique_ptr<sources::Scene> scene;
  std::vector<FrameSource*> sensors;
  std::vector<Routine> routines;
  LoopPorts ports;
  LoopSettings settings;
  std::unique_ptr<FrameLoop> loop;

  // One replay source per name, each of frames.
  void replay(const std::vector<Skeleton>& frames, bool repeat,
              std::initializer_list<const char*> names = {"a", "b"}) {
    for (const char* n : names) {
      replays.push_back(
          std::make_unique<sources::ReplaySource>(frames, SensorInfo{"replay", n, n}, clock, repeat));
      sensors.push_back(replays.back().get());
    }
  }
  // The virtual room (two sensors at skeleton level unless options say otherwise).
  ::testing::AssertionResult virtualRoom(const sources::SceneOptions& options = {}) {
    auto s = test::demoScene(clock, options);
    if (!s) return ::testing::AssertionFailure() << s.error().message;
    scene = std::move(*s);
    sensors.assign(scene->sources().begin(), scene->sources().end());
    return ::testing::AssertionSuccess();
  }
  void pressStartAtHalfASecond() {
    script.add(kS / 2, kiosk::Button::Start);
    inputs.push_back(&script);
  }
  // Builds (again: the last loop goes first) and starts the loop; calibrated: as if the sensors had
  // been calibrated before.
  ::testing::AssertionResult start(bool calibrated = false) {
    loop.reset();
    ports.sources = sensors;
    if (ports.screen == nullptr) ports.screen = &screen;
    if (ports.inputs.empty()) ports.inputs = inputs;
    auto fl = FrameLoop::create(clock, ports, routines, settings);
    if (!fl) return ::testing::AssertionFailure() << fl.error().message;
    loop = std::move(*fl);
    if (calibrated) {
      Calibration c;
      c.sensorCount = sensors.size();
      loop->restoreCalibration(c, {});
    }
    if (!loop->start()) return ::testing::AssertionFailure() << "the loop did not start";
    return ::testing::AssertionSuccess();
  }
  // Steps until the kiosk is in state or the clock reaches untilUs.
  bool stepUntil(kiosk::State state, std::int64_t untilUs) {
    while (loop->kiosk().state() != state && clock.nowUs() < untilUs) loop->step();
    return loop->kiosk().state() == state;
  }
  void stepFor(std::int64_t us) {
    const std::int64_t until = clock.nowUs() + us;
    while (clock.nowUs() < until) loop->step();
  }
};

TEST(FrameLoop, SteadyStateFramesAllocateNothingWithTwoSensors) {
  if (!test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  SimulatedClock clock;
  LoopBench bench(clock);
  ASSERT_TRUE(bench.virtualRoom());
  auto routine = virtualRoutine(virt::Exercise::BarCurl, 14.0,
                                demo::halfResolution(virt::kinectV1Intrinsics()));  // 420 frames
  ASSERT_TRUE(routine) << routine.error().message;
  bench.routines.push_back(std::move(*routine));
  bench.pressStartAtHalfASecond();
  ASSERT_TRUE(bench.start());
  ASSERT_TRUE(bench.stepUntil(kiosk::State::Session, 30 * kS));
  FrameLoop& fl = *bench.loop;
  ASSERT_TRUE(fl.repetitions().counting()) << "the repetition stage counts these frames";
  bench.scene->person().begin(static_cast<double>(bench.clock.nowUs()) * 1e-6);
  for (int i = 0; i < 60; ++i) fl.step();  // warm-up
  const std::uint64_t fused0 = fl.counters().fused, graded0 = fl.counters().graded;
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    while (fl.counters().fused < fused0 + 300 && fl.kiosk().state() == kiosk::State::Session)
      fl.step();
    allocations = counter.count();
  }
  fl.stop();
  EXPECT_GE(fl.counters().fused, fused0 + 300);
  EXPECT_GE(fl.counters().graded, graded0 + 290) << "the frames counted were not graded";
  EXPECT_EQ(fl.counters().framesPerSensor[0] > 300 && fl.counters().framesPerSensor[1] > 300,
            true);
  EXPECT_EQ(allocations, 0u);
  if (!bench.screen.laysOut()) std::printf("no EGL: the screens were filled but not laid out\n");
}

// The countdown's frames (the person standing in the start pose, voted and in the body frame)
// reach the grading stage, which measures the session's noise floor on them when it begins.
TEST(FrameLoop, TheSessionsNoiseFloorIsMeasuredOnTheCountdown) {
  SimulatedClock clock;
  LoopBench bench(clock);
  ASSERT_TRUE(bench.virtualRoom());
  auto routine =
      virtualRoutine(virt::Exercise::BarCurl, 6.0, demo::halfResolution(virt::kinectV1Intrinsics()));
  ASSERT_TRUE(routine) << routine.error().message;
  bench.routines.push_back(std::move(*routine));
  bench.pressStartAtHalfASecond();
  ASSERT_TRUE(bench.start());
  ASSERT_TRUE(bench.stepUntil(kiosk::State::Session, 30 * kS));
  bench.loop->stop();
  // Measured (a limb length is known only where Tracked still frames were seen), and not the
  // typical model's value.
  const FeatureNoise& n = bench.loop->grading().userNoise();
  const FeatureNoise typical = typicalFeatureNoise();
  std::size_t measured = 0;
  for (std::size_t i = 1; i < kJointCount; ++i)
    measured += n.length[i] > 0 && n.sigma[i] != typical.sigma[i] ? 1 : 0;
  EXPECT_GE(measured, 15u) << "of 19 features";
}

TEST(FrameLoop, WatchdogIsFedOnlyWhileFramesReachTheScreen) {
  SimulatedClock clock;
  test::CountingWatchdog dog(clock);
  StallingScreen stalling(30);
  LoopBench bench(clock);
  bench.replay(test::standingRecording(300), true);
  bench.routines.push_back(test::standingRoutine("stand", 60));
  bench.ports.watchdog = &dog;

  // Flowing: fed all along.
  ASSERT_TRUE(bench.start());
  EXPECT_TRUE(dog.readied);
  const std::int64_t until = bench.clock.nowUs() + 5 * kS;
  bench.stepFor(5 * kS);
  bench.loop->stop();
  EXPECT_GE(dog.feeds, 15u);  // about four a second
  EXPECT_GE(dog.lastFeedUs, until - kS / 2);

  // The screen stops completing frames after one second: the feeding stops within the window.
  dog.feeds = 0;
  bench.ports.screen = &stalling;
  ASSERT_TRUE(bench.start());
  const std::int64_t t0 = bench.clock.nowUs();
  bench.stepFor(6 * kS);
  bench.loop->stop();
  EXPECT_GT(dog.feeds, 0u);
  const std::int64_t lastShown = t0 + 30 * 50'000;  // 30 frames at most ~50 ms apart
  EXPECT_LE(dog.lastFeedUs, lastShown + bench.settings.watchdogWindowUs);
  EXPECT_LT(dog.lastFeedUs, t0 + 6 * kS - 3 * kS)
      << "the watchdog was still fed after the screen stalled";
  EXPECT_GT(bench.loop->counters().fused, 100u)
      << "sensor frames kept flowing; only the screen stalled";
}

// A USB button through the real ButtonPort and evdev reader, on a pipe: unplugged (the pipe's
// writer gone: POLLHUP and end of file, as an unplugged device gives), it leaves the loop's poll
// set, the screen and the journal say so and the rest goes on; back, it is taken again.
TEST(FrameLoop, AnUnpluggedButtonIsDroppedSaidOnTheScreenAndTakenBackWhenItReturns) {
  int first[2], second[2];
  ASSERT_EQ(pipe2(first, O_CLOEXEC | O_NONBLOCK), 0);
  ASSERT_EQ(pipe2(second, O_CLOEXEC | O_NONBLOCK), 0);
  std::atomic<bool> back{false};
  SimulatedClock clock;
  ButtonPort button(input::evdevButtonsOnFd(
                        first[0], {{kiosk::Button::Start, KEY_ENTER}},
                        [&] { return back.load() ? std::exchange(second[0], -1) : -1; },
                        std::chrono::milliseconds(5)),
                    {30'000, 1'500'000}, clock);
  service::LogQueue log(64);
  LoopBench bench(clock);
  bench.replay(test::standingRecording(300), true, {"a"});
  bench.routines.push_back(test::standingRoutine("stand", 60));
  bench.inputs.push_back(&button);
  bench.ports.log = &log;
  ASSERT_TRUE(bench.start());
  FrameLoop& fl = *bench.loop;
  bench.stepFor(kS);
  ASSERT_EQ(fl.kiosk().state(), kiosk::State::Idle);

  close(first[1]);  // unplugged
  const std::uint64_t iterations = fl.counters().iterations;
  const std::int64_t t1 = clock.nowUs();
  for (int k = 0; k < 2000 && clock.nowUs() < t1 + kS / 2; ++k) fl.step();
  EXPECT_EQ(fl.counters().inputLosses, 1u);
  EXPECT_FALSE(button.healthy());
  EXPECT_EQ(button.fd(), -1);
  EXPECT_EQ(fl.kiosk().state(), kiosk::State::Message);
  EXPECT_EQ(fl.kiosk().messageTopic(), kiosk::MessageTopic::ButtonsLost);
  const auto* m = std::get_if<display::MessageScreen>(&fl.currentScreen());
  ASSERT_NE(m, nullptr);
  EXPECT_NE(m->title.find("unplugged"), std::string::npos) << m->title;
  // A hung-up descriptor left in the poll set made every poll return at once: the loop spun.
  EXPECT_LT(fl.counters().iterations - iterations, 200u) << "the loop spun";
  bool told = false;
  for (service::LogRecord r; log.pop(r);)
    told = told || std::string_view(r.format).find("unplugged") != std::string_view::npos;
  EXPECT_TRUE(told) << "the journal was not told";

  back = true;  // plugged in again
  for (int k = 0; k < 400 && !button.healthy(); ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    fl.step();
  }
  ASSERT_TRUE(button.healthy());
  fl.step();
  EXPECT_EQ(fl.kiosk().messageTopic(), kiosk::MessageTopic::ButtonsBack);
  fl.stop();
  close(second[1]);
}

// A press read inside its debounce window is not an event yet: the port must ask the loop to
// look again (a wake-up), or the press waits for whatever wakes the loop next.
TEST(ButtonPort, APressInsideTheDebounceWindowSchedulesAWakeUp) {
  class OnePress final : public ButtonInput {
   public:
    int pollFd() const noexcept override { return -1; }
    std::size_t readEdges(std::span<ButtonEdge> out) noexcept override {
      if (given_ || out.empty()) return 0;
      given_ = true;
      out[0] = {Button::Start, true, monotonicNowNs() / 1000};
      return 1;
    }

   private:
    bool given_ = false;
  };
  SteadyClock clock;
  ButtonPort port(std::make_unique<OnePress>(), {30'000, 1'500'000}, clock);
  kiosk::ButtonEvent e;
  EXPECT_FALSE(port.next(clock.nowUs(), e));  // read, not settled
  EXPECT_NE(port.nextDueUs(), kNever) << "no wake-up for the press being debounced";
  EXPECT_LE(port.nextDueUs(), clock.nowUs() + 30'000);
  std::this_thread::sleep_for(std::chrono::milliseconds(40));
  EXPECT_FALSE(port.next(clock.nowUs(), e));  // settled: held, a press to come on release
  EXPECT_NE(port.nextDueUs(), kNever) << "held: the long press is watched";
}

// Nobody in view during a session (a start press in an empty room, a person who walked away):
// the frames without anyone are not graded (paused, said on the screen), and after the timeout
// the session ends unstored with a screen that says so.
TEST(FrameLoop, ASessionWithNobodyInViewPausesThenEndsUnstored) {
  for (const std::size_t presentFrames : {std::size_t{0}, std::size_t{240}}) {
    SCOPED_TRACE(presentFrames == 0 ? "an empty room" : "a person who walked away");
    std::vector<Skeleton> frames = test::standingRecording(presentFrames + 1500);
    for (std::size_t k = presentFrames; k < frames.size(); ++k)
      frames[k].state.fill(TrackingState::NotTracked);
    SimulatedClock clock;
    const auto dir = test::scratchDir("absent");
    auto writer = store::SessionWriter::start(store::sessionDbPath(dir.string()));
    ASSERT_TRUE(writer) << writer.error().message;
    LoopBench bench(clock);
    bench.replay(frames, false);
    bench.routines.push_back(test::standingRoutine("stand", 3000));
    bench.pressStartAtHalfASecond();
    bench.ports.sessions = writer->get();
    bench.settings.timings.countdownUs = 0;
    ASSERT_TRUE(bench.start(true));
    FrameLoop& fl = *bench.loop;
    const std::int64_t t0 = clock.nowUs();  // the replays' first frame
    ASSERT_TRUE(bench.stepUntil(kiosk::State::Session, 5 * kS));
    const std::int64_t begun = clock.nowUs();
    const std::int64_t away =
        std::max(begun, t0 + static_cast<std::int64_t>(presentFrames) * 33'333);
    bool sawPause = false;
    while (fl.kiosk().state() == kiosk::State::Session && clock.nowUs() < begun + 40 * kS) {
      fl.step();
      if (const auto* ses = std::get_if<display::SessionScreen>(&fl.currentScreen()))
        sawPause = sawPause || ses->notice.find("nobody in view") != std::string::npos;
    }
    EXPECT_TRUE(sawPause) << "the session screen never said it paused";
    EXPECT_EQ(fl.kiosk().state(), kiosk::State::Message);
    EXPECT_EQ(fl.kiosk().messageTopic(), kiosk::MessageTopic::NobodyInView);
    EXPECT_NEAR(static_cast<double>(clock.nowUs() - away), 15e6, 0.5e6);
    EXPECT_EQ(fl.counters().abandoned, 1u);
    EXPECT_LE(fl.counters().graded, presentFrames + 2) << "the empty room was graded";
    EXPECT_GT(fl.counters().pausedFrames, 300u);
    EXPECT_FALSE(fl.lastSession().valid);
    fl.stop();
    (*writer)->drain();
    EXPECT_EQ((*writer)->committed(), 0u) << "a session with nobody in view was stored";
  }
}

// A non-finite joint from a source or a tracker never reaches voting or the DTW: it comes out
// of the tracking stage NotTracked, and a session whose frames all carry one is graded finitely.
TEST(FrameLoop, NonFiniteJointsAreNotTrackedBeforeVotingAndGrading) {
  std::vector<Skeleton> frames = test::standingRecording(900);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    frames[k].position[k % kJointCount].x() = std::numeric_limits<float>::quiet_NaN();
    frames[k].position[(k + 7) % kJointCount].z() = std::numeric_limits<float>::infinity();
  }
  SimulatedClock clock;
  LoopBench bench(clock);
  bench.replay(frames, true);
  auto stage = TrackingStage::create(*bench.sensors[0]);
  ASSERT_TRUE(stage);
  SensorFrame f;
  f.skeleton = frames[3];
  const Skeleton& out = stage->skeletonOf(f, std::nullopt);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_TRUE(out.position[j].allFinite()) << j;
  EXPECT_EQ(out.state[3], TrackingState::NotTracked);
  EXPECT_EQ(out.state[10], TrackingState::NotTracked);
  EXPECT_EQ(out.state[4], TrackingState::Tracked);
  EXPECT_EQ(stage->nonFiniteJoints(), 2u);

  bench.routines.push_back(test::standingRoutine("stand", 120));
  bench.pressStartAtHalfASecond();
  ASSERT_TRUE(bench.start(true));
  FrameLoop& fl = *bench.loop;
  // The session is scored on the grading worker in real time while the simulated clock runs on:
  // past 30 simulated seconds, scoring may still take real time (long under emulation).
  const auto scoringDeadline = std::chrono::steady_clock::now() + std::chrono::minutes(2);
  while (fl.kiosk().state() != kiosk::State::Result &&
         (clock.nowUs() < 30 * kS || (fl.kiosk().state() == kiosk::State::Scoring &&
                                      std::chrono::steady_clock::now() < scoringDeadline))) {
    fl.step();
  }
  fl.stop();
  ASSERT_EQ(fl.kiosk().state(), kiosk::State::Result);
  ASSERT_TRUE(fl.lastSession().valid);
  EXPECT_TRUE(std::isfinite(fl.lastSession().sessionCost));
  for (const Vec3& p : fl.userInBodyFrame().position) EXPECT_TRUE(p.allFinite());
}

// A sensor replaced on its port voids the calibration: the screen asks for a new one, the next
// start calibrates first (not left out of the voting silently and for good).
TEST(FrameLoop, AReplacedSensorVoidsTheCalibrationAndTheScreenAsksForANewOne) {
  SimulatedClock clock;
  test::ForwardingSource b(test::standingRecording(300), "b", clock);
  LoopBench bench(clock);
  bench.replay(test::standingRecording(300), true, {"a"});
  bench.sensors.push_back(&b);
  bench.routines.push_back(test::standingRoutine("stand", 60));
  ASSERT_TRUE(bench.start(true));
  FrameLoop& fl = *bench.loop;
  bench.stepFor(kS);
  ASSERT_TRUE(fl.kiosk().calibrated());
  b.replaced = true;
  bench.stepFor(kS);
  fl.stop();
  test::expectRecalibrationAskedFor(fl, 1);
}

TEST(FrameLoop, DepthSourcesGoThroughBodyTrackingIntoFusedFrames) {
  SimulatedClock clock;
  LoopBench bench(clock);
  sources::SceneOptions so;
  so.level = SourceLevel::Depth;
  so.placements = {"front"};
  ASSERT_TRUE(bench.virtualRoom(so));
  bench.routines.push_back(test::standingRoutine("stand", 60));
  ASSERT_TRUE(bench.start());
  bench.stepFor(3 * kS);
  bench.loop->stop();
  EXPECT_GT(bench.loop->counters().fused, 0u) << "no depth frame reached the fused skeleton";
}

TEST(ReplaySource, ASimulateFolderReplaysAsOneSensorPerSubfolderAtItsTimes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("tandem-replay-" + std::to_string(getpid()));
  fs::create_directories(dir / "front");
  fs::create_directories(dir / "left45");
  const auto frames = test::standingRecording(30);
  for (const char* s : {"front", "left45"})
    std::ofstream(dir / s / "skeleton.csv") << encodeTandemCsv(frames);
  SimulatedClock clock;
  auto sources = sources::openReplay(dir.string(), clock, false);
  ASSERT_TRUE(sources) << sources.error().message;
  ASSERT_EQ(sources->size(), 2u);
  EXPECT_EQ((*sources)[0]->info().bus, "front");
  EXPECT_EQ((*sources)[1]->info().bus, "left45");
  FrameSource& s = *(*sources)[0];
  ASSERT_TRUE(s.start());
  SensorFrame f;
  EXPECT_TRUE(s.take(f));  // frame 0 is due at once
  EXPECT_FALSE(s.take(f));
  EXPECT_EQ(s.nextDueUs(clock.nowUs()), clock.nowUs() + 33'333);
  pollfd none{};
  clock.wait(std::span(&none, 0), 100'000);  // 3 frames later: the newest wins, two dropped
  EXPECT_TRUE(s.take(f));
  EXPECT_EQ(f.sequence, 3u);
  EXPECT_EQ(s.counters().dropped, 2u);
  fs::remove_all(dir);

  auto missing = sources::openReplay((dir / "nothing").string(), clock, false);
  ASSERT_FALSE(missing);
}

TEST(FramePairing, WaitsForEverySensorPresentOrHalfAPeriod) {
  FramePairing p;
  p.configure(2, 33'333, 16'667);
  Skeleton a, b;
  a.timestampUs = 1'000'000;
  b.timestampUs = 1'005'000;
  p.offer(0, a, 100, 1);
  EXPECT_FALSE(p.ready(3, 100));
  EXPECT_EQ(p.deadlineUs(), 100 + 16'667);
  EXPECT_TRUE(p.ready(1, 100));  // sensor 2 is not present: no need to wait
  EXPECT_TRUE(p.ready(3, 100 + 16'667));
  p.offer(1, b, 200, 2);
  EXPECT_TRUE(p.ready(3, 200));
  std::array<Skeleton, 2> out;
  std::int64_t arrival = 0;
  EXPECT_EQ(p.take(out, arrival), 3u);
  EXPECT_EQ(arrival, 1);
  // Sensor 2's frame is now more than a period older than sensor 1's new one: left out.
  a.timestampUs = 1'050'000;
  p.offer(0, a, 300, 3);
  EXPECT_EQ(p.take(out, arrival), 1u);
  EXPECT_EQ(out[1].state[0], TrackingState::NotTracked);
}

TEST(LoopTimings, HistogramQuantilesWithinABucket) {
  Histogram h;
  for (int i = 1; i <= 1000; ++i) h.record(static_cast<double>(i));
  EXPECT_NEAR(h.quantile(0.5), 500, 500 * 0.1);
  EXPECT_NEAR(h.quantile(0.99), 990, 990 * 0.1);
  EXPECT_EQ(h.count(), 1000u);
}

}  // namespace
}  // namespace tandem::loop
