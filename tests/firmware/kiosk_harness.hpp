#pragma once
// What the kiosk's loop-level tests share: a test's files (test_files.hpp), a screen that takes
// every frame at once (the screens are filled as in the kiosk; nothing is rasterised), the demo at
// a test's pace, the demo's room, an observer that starts the virtual person when a session or a
// take begins, a watchdog that notes its feeds, a person standing still at 2.5 m, a replayed
// sensor whose port the test controls, and a loop on two replays of that person.

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/routine.hpp"
#include "demo/demo_run.hpp"
#include "display/offscreen_backend.hpp"
#include "loop/clock.hpp"
#include "loop/frame_loop.hpp"
#include "loop/loop_ports.hpp"
#include "test_files.hpp"
#include "sources/replay_source.hpp"
#include "sources/virtual_scene.hpp"

namespace tandem::test {

class InstantScreen final : public loop::ScreenSink {
 public:
  bool busy() const noexcept override { return false; }
  int completionFd() const noexcept override { return -1; }
  bool show(const display::Screen&) noexcept override {
    ++shown;
    return true;
  }
  bool onCompletion() noexcept override { return true; }
  std::uint64_t failures() const noexcept override { return 0; }
  std::uint64_t shown = 0;
};

// Whether off-screen EGL works here (the demo draws its screens with it).
inline bool haveEgl() {
  static const bool ok = display::OffscreenBackend::create({64, 64}).has_value();
  return ok;
}

// The demo at a test's pace: the bar curl by another person than the expert (person 3), on a
// simulated clock, drawn off-screen at 320x180 and saved nowhere, the sensors at half resolution,
// the result held 0.2 s.
inline demo::DemoOptions quickDemo(bool mistake) {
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
  return o;
}

// The demo's room (sources/virtual_scene.hpp) at the demo's half resolution: two virtual Kinects
// (front, left45) at skeleton level unless the options say otherwise; around the options' person,
// or around a person of the test's own.
inline Result<std::unique_ptr<sources::Scene>> demoScene(
    loop::Clock& clock, sources::SceneOptions options = {},
    std::shared_ptr<const virt::MotionSource> person = nullptr) {
  options.intrinsics = demo::halfResolution(virt::kinectV1Intrinsics());
  if (person) return sources::Scene::create(clock, options, std::move(person));
  return sources::Scene::create(clock, options);
}

// The person exercises from the start of each session (or take) and stands still after it, as
// the demo's person does.
template <class Person>
class PersonCue final : public loop::LoopObserver {
 public:
  explicit PersonCue(Person& p) : person_(p) {}
  void onState(kiosk::State, kiosk::State to, std::int64_t nowUs) noexcept override {
    if (to == kiosk::State::Session) person_.begin(static_cast<double>(nowUs) * 1e-6);
    if (to == kiosk::State::Result) person_.standStill();
    if (to == kiosk::State::Result) ++results;
  }
  int results = 0;

 private:
  Person& person_;
};

// A routine of a person standing still, `frames` long (quick to grade; the cost is no matter).
inline Routine standingRoutine(const std::string& id, std::size_t frames) {
  Routine r;
  r.id = id;
  r.name = "Stand " + id;
  Skeleton s;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    s.position[j] = Vec3(0.01f * static_cast<float>(j % 5), 0.05f * static_cast<float>(j), 0.0f);
    s.state[j] = TrackingState::Tracked;
  }
  for (std::size_t k = 0; k < frames; ++k) {
    s.timestampUs = static_cast<std::int64_t>(k) * 33'333;
    r.frames.push_back(s);
  }
  return r;
}

// Notes when the loop readied and fed it (on the loop's clock).
class CountingWatchdog final : public loop::WatchdogPort {
 public:
  explicit CountingWatchdog(const loop::Clock& c) : clock_(c) {}
  void ready() noexcept override { readied = true; }
  void feed() noexcept override {
    ++feeds;
    lastFeedUs = clock_.nowUs();
  }
  void stopping() noexcept override {}
  bool readied = false;
  std::uint64_t feeds = 0;
  std::int64_t lastFeedUs = -1;

 private:
  const loop::Clock& clock_;
};

// A recording of a person standing still in the routine's start pose, 2.5 m from the sensor.
inline std::vector<Skeleton> standingRecording(std::size_t frames) {
  std::vector<Skeleton> out = standingRoutine("stand", frames).frames;
  for (auto& st : out)
    for (auto& p : st.position) p.z() += 2.5f;
  return out;
}

// A replayed sensor (serial and port `name`, repeating) whose port the test controls, forwarding
// to the replay: it can go silent (away: unplugged, its frames taken and thrown away), read a
// gravity the test sets (none: no accelerometer), and report a replaced sensor (the Kinect
// driver's calibrationInvalid(), until the box is calibrated again).
class ForwardingSource final : public FrameSource {
 public:
  ForwardingSource(std::vector<Skeleton> frames, const std::string& name, const loop::Clock& clock)
      : inner_(std::move(frames), {"replay", name, name}, clock, true) {}
  const SensorInfo& info() const override { return inner_.info(); }
  SourceLevel level() const noexcept override { return inner_.level(); }
  Intrinsics intrinsics() const noexcept override { return inner_.intrinsics(); }
  Result<void> start() override { return inner_.start(); }
  void stop() noexcept override { inner_.stop(); }
  int readyFd() const noexcept override { return inner_.readyFd(); }
  std::int64_t nextDueUs(std::int64_t nowUs) const noexcept override {
    return inner_.nextDueUs(nowUs);
  }
  bool take(SensorFrame& out) noexcept override { return inner_.take(out) && !away; }
  SensorCounters counters() const noexcept override { return inner_.counters(); }
  std::optional<Vec3> gravity() const noexcept override { return gravityNow; }
  bool calibrationInvalid() const noexcept override { return replaced; }
  void acknowledgeCalibration() noexcept override { replaced = false; }

  bool away = false;
  std::optional<Vec3> gravityNow;
  bool replaced = false;

 private:
  sources::ReplaySource inner_;
};

// A sensor's calibration voided (replaced or moved): the kiosk is no longer calibrated, so the
// next start calibrates first, and the screen asks for a new calibration naming the sensor.
inline void expectRecalibrationAskedFor(const loop::FrameLoop& fl, std::size_t sensor) {
  EXPECT_FALSE(fl.kiosk().calibrated()) << "the next start would not calibrate";
  EXPECT_EQ(fl.kiosk().state(), kiosk::State::Message);
  EXPECT_EQ(fl.kiosk().messageTopic(), kiosk::MessageTopic::Recalibrate);
  EXPECT_EQ(fl.kiosk().messageSensor(), sensor);
  const auto* m = std::get_if<display::MessageScreen>(&fl.currentScreen());
  ASSERT_NE(m, nullptr);
  EXPECT_NE(m->title.find("moved or replaced"), std::string::npos) << m->title;
}

// Two replayed sensors ("a" and "b") of a person standing still, repeating, and the standing
// routine: a loop that runs for as long as a test needs. The test puts its screen, watchdog,
// inputs and observer in ports before startLoop().
class StandingReplays {
 public:
  explicit StandingReplays(loop::Clock& clock)
      : clock_(clock),
        a_(standingRecording(300), {"replay", "a", "a"}, clock, true),
        b_(standingRecording(300), {"replay", "b", "b"}, clock, true) {
    ports.sources = sources_;
  }
  StandingReplays(const StandingReplays&) = delete;
  StandingReplays& operator=(const StandingReplays&) = delete;

  // The loop on these ports, created and started.
  Result<std::unique_ptr<loop::FrameLoop>> startLoop(const loop::LoopSettings& settings = {}) {
    auto fl = loop::FrameLoop::create(clock_, ports, routines, settings);
    if (!fl) return fl;
    if (auto started = (*fl)->start(); !started) return std::unexpected(started.error());
    return fl;
  }

  loop::LoopPorts ports;
  std::vector<Routine> routines{standingRoutine("stand", 60)};

 private:
  loop::Clock& clock_;
  sources::ReplaySource a_, b_;
  std::array<FrameSource*, 2> sources_{&a_, &b_};
};

}  // namespace tandem::test
