// Repetitions on the kiosk (SPEC §8, §10): a virtual person curls the bar as the expert shows it
// (the expert's recording holds two repetitions), through the FrameLoop as in the kiosk (two
// skeleton-level virtual Kinects, calibration, voting, grading): the session screen counts
// "0 of 2", "1 of 2" (and "2 of 2") as they are done, and the result and the session's outcome hold
// the count, the main joint's range against the expert's, and each repetition's ranges.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "demo/demo_run.hpp"
#include "demo/scripted_input.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "loop/virtual_routine.hpp"

namespace tandem::loop {
namespace {

constexpr std::int64_t kS = 1'000'000;
using kiosk::State;

// The bar curl as the expert shows it, from the session's start; the start pose before it.
class CurlingPerson final : public virt::MotionSource {
 public:
  explicit CurlingPerson(std::uint64_t seed)
      : curl_(virt::exerciseClip(virt::Exercise::BarCurl, false),
              virt::PersonVariation::fromSeed(seed)) {}
  std::array<Vec3, kJointCount> jointsAt(double seconds) const noexcept override {
    const double start = startS_.load(std::memory_order_relaxed);
    return virt::poseJoints(curl_.poseAt(seconds < start ? 0.0 : seconds - start),
                            curl_.dimensions());
  }
  const virt::BodyShape& shape() const noexcept override { return curl_.shape(); }
  void begin(double atSeconds) noexcept { startS_.store(atSeconds); }
  void standStill() noexcept { startS_.store(1e30); }

 private:
  virt::Performance curl_;
  std::atomic<double> startS_{1e30};
};

// Notes every count the session screen showed, in order, and the last result screen.
class CountingScreen final : public ScreenSink {
 public:
  bool busy() const noexcept override { return false; }
  int completionFd() const noexcept override { return -1; }
  bool show(const display::Screen& s) noexcept override {
    if (const auto* session = std::get_if<display::SessionScreen>(&s)) {
      if (counts.empty() || counts.back() != session->repetitions)
        counts.push_back(session->repetitions);
    }
    if (const auto* r = std::get_if<display::ResultScreen>(&s)) result = *r;
    return true;
  }
  bool onCompletion() noexcept override { return true; }
  std::uint64_t failures() const noexcept override { return 0; }
  std::vector<std::string> counts;
  display::ResultScreen result;
};

TEST(KioskRepetitions, TheSessionScreenCountsLiveAndTheResultShowsTheCountAndTheMainRange) {
  SimulatedClock clock;
  const Intrinsics intr = demo::halfResolution(virt::kinectV1Intrinsics());
  auto person = std::make_shared<CurlingPerson>(5);
  sources::SceneOptions room;
  room.person = 5;
  auto scene = test::demoScene(clock, room, person);
  ASSERT_TRUE(scene) << scene.error().message;
  auto curl = virtualRoutine(virt::Exercise::BarCurl, 8.0, intr);
  ASSERT_TRUE(curl) << curl.error().message;
  std::vector<Routine> routines{std::move(*curl)};

  CountingScreen screen;
  demo::ScriptedInput script;
  InputPort* inputs[] = {&script};
  test::PersonCue<CurlingPerson> cue(*person);
  LoopPorts ports;
  ports.sources = (*scene)->sources();
  ports.screen = &screen;
  ports.inputs = inputs;
  ports.observer = &cue;
  auto created = FrameLoop::create(clock, ports, routines, {});
  ASSERT_TRUE(created) << created.error().message;
  FrameLoop& fl = **created;
  ASSERT_TRUE(fl.start());
  ASSERT_TRUE(fl.repetitions().counting()) << "the expert's bar curl repeats";
  const std::size_t target = fl.repetitions().target();
  EXPECT_EQ(target, 2u) << "8 s of the virtual expert's curl: two repetitions";
  const auto runUntil = [&](auto pred, std::int64_t limitUs) {
    const std::int64_t until = clock.nowUs() + limitUs;
    while (!pred() && clock.nowUs() < until) fl.step();
    return pred();
  };
  script.add(clock.nowUs() + kS / 2, kiosk::Button::Start);
  ASSERT_TRUE(runUntil([&] { return fl.kiosk().state() == State::Session; }, 40 * kS));
  ASSERT_TRUE(runUntil([&] { return fl.kiosk().state() == State::Result; }, 30 * kS));
  fl.step();  // the result screen drawn
  fl.stop();

  std::string shown;
  for (const std::string& c : screen.counts) shown += "[" + c + "] ";
  std::printf("session screen counts: %s\n", shown.c_str());
  std::vector<std::string> expected;
  for (std::size_t k = 0; k <= target; ++k)
    expected.push_back(std::to_string(k) + " of " + std::to_string(target));
  // One by one, never back; the last may close only as the session ends (the arm on its way
  // down when the routine's time is up), so it is on the result.
  ASSERT_GE(screen.counts.size(), target) << shown;
  ASSERT_LE(screen.counts.size(), expected.size()) << shown;
  expected.resize(screen.counts.size());
  EXPECT_EQ(screen.counts, expected) << "counted one by one, never back: " << shown;

  const store::SessionReps& reps = fl.lastSession().reps;
  ASSERT_TRUE(reps.known());
  EXPECT_EQ(reps.counted, target);
  EXPECT_EQ(reps.target, target);
  const std::size_t main = reps.mainAngle;
  ASSERT_TRUE(reps.worked(main));
  const std::string_view mainName = motionAngleName(main);
  EXPECT_NE(mainName.find("elbow flexion"), std::string_view::npos) << mainName;
  std::printf("%.*s reached %.1f of %.1f degrees\n", static_cast<int>(mainName.size()),
              mainName.data(), static_cast<double>(reps.reached[main]),
              static_cast<double>(reps.rangeTarget[main]));
  // Another person than the expert, doing it right: within a few tens of degrees of the expert.
  EXPECT_NEAR(reps.reached[main], reps.rangeTarget[main], 25.0f);
  // Each counted repetition's ranges are kept: their mean is the session's, and an angle the
  // routine does not work has none.
  ASSERT_EQ(reps.repetitions().size(), reps.counted);
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    float sum = 0;
    for (const MotionAngles& r : reps.repetitions()) {
      EXPECT_EQ(std::isnan(r[a]), !reps.worked(a)) << motionAngleName(a);
      sum += r[a];
    }
    if (reps.worked(a)) {
      EXPECT_NEAR(sum / static_cast<float>(reps.counted), reps.reached[a], 1e-3f)
          << motionAngleName(a);
    }
  }

  EXPECT_EQ(screen.result.repetitions, "Repetitions: 2 of 2");
  char range[96];
  std::snprintf(range, sizeof range, " elbow flexion %.0f\xc2\xb0 of %.0f\xc2\xb0",
                static_cast<double>(reps.reached[main]),
                static_cast<double>(reps.rangeTarget[main]));
  EXPECT_NE(screen.result.rangeOfMotion.find(range), std::string::npos)
      << screen.result.rangeOfMotion;
  EXPECT_TRUE(screen.result.rangeOfMotion.starts_with("Left") ||
              screen.result.rangeOfMotion.starts_with("Right"))
      << screen.result.rangeOfMotion;
}

}  // namespace
}  // namespace tandem::loop
