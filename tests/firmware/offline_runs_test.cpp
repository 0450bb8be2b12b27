// The offline runs (a simulated clock: `tandem demo --fast`, `tandem routines make`) are
// reproducible: the loop's time stands while a worker has the loop's work (the calibration's
// solve, the session's close), so the countdown, the session and the virtual person's
// performance on the sensors' frames start at the same instant however long the worker took,
// and two runs of the same performance through the body tracker grade alike to the bit.

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "demo/scripted_input.hpp"
#include "demo/tracker_floor.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "loop/virtual_routine.hpp"

namespace tandem::loop {
namespace {

constexpr std::int64_t kS = 1'000'000;

// The loop's instants of the kiosk's steps (on the loop's clock, told on the loop's thread).
class StepTimes final : public LoopObserver {
 public:
  explicit StepTimes(sources::WaitingPerson& person) : person_(person) {}
  void onState(kiosk::State, kiosk::State to, std::int64_t nowUs) noexcept override {
    if (to == kiosk::State::Countdown) countdownUs = nowUs;
    if (to == kiosk::State::Session) {
      sessionUs = nowUs;
      person_.begin(static_cast<double>(nowUs) * 1e-6);
    }
    if (to == kiosk::State::Scoring) scoringUs = nowUs;
    if (to == kiosk::State::Result) {
      resultUs = nowUs;
      person_.standStill();
    }
  }
  std::int64_t countdownUs = -1, sessionUs = -1, scoringUs = -1, resultUs = -1;

 private:
  sources::WaitingPerson& person_;
};

struct GivenCue {
  std::int64_t timeUs = 0;
  std::string text;
  bool operator==(const GivenCue&) const = default;
};

// What a run measured: when its steps began, the grading, the coaching.
struct OfflineRun {
  std::int64_t collectedUs = -1;  // the calibration's frames all collected (the solve asked)
  std::int64_t solvedUs = -1;     // the solve's result installed
  std::int64_t countdownUs = -1, sessionUs = -1, scoringUs = -1, resultUs = -1;
  std::uint64_t graded = 0;
  std::uint64_t dropped = 0;                         // the sensors' frames never taken by the loop
  std::array<std::uint64_t, 2> rendered{}, taken{};  // per sensor
  float sessionCost = 0;
  int score = 0;
  JointCosts rankingCosts{};
  std::vector<GivenCue> cues;
};

// Person 3's bar curl (one repetition) seen by the demo's two virtual Kinects at depth level
// (half resolution) through the loop's body trackers, graded against the expert's, on a screen
// that takes every frame at once: from the start press to the result.
OfflineRun depthSession(LoopSettings settings = {}) {
  OfflineRun run;
  SimulatedClock clock;
  sources::SceneOptions so;
  so.exercise = virt::Exercise::BarCurl;
  so.person = 3;
  so.level = SourceLevel::Depth;
  auto scene = test::demoScene(clock, so);
  EXPECT_TRUE(scene) << scene.error().message;
  if (!scene) return run;
  auto routine = virtualRoutine(virt::Exercise::BarCurl);
  EXPECT_TRUE(routine) << routine.error().message;
  if (!routine) return run;
  const std::vector<Routine> routines{*routine};
  test::InstantScreen screen;
  demo::ScriptedInput start;
  start.add(kS / 2, kiosk::Button::Start);
  StepTimes times((*scene)->person());
  LoopPorts ports;
  ports.sources = (*scene)->sources();
  ports.screen = &screen;
  const std::array<InputPort*, 1> inputs{&start};
  ports.inputs = inputs;
  ports.observer = &times;
  auto fl = FrameLoop::create(clock, ports, routines, settings);
  EXPECT_TRUE(fl) << fl.error().message;
  if (!fl) return run;
  FrameLoop& loop = **fl;
  EXPECT_TRUE(loop.start());
  const std::int64_t limit = 60 * kS;
  while (times.resultUs < 0 && clock.nowUs() < limit) {
    loop.step();
    if (loop.kiosk().state() != kiosk::State::Calibrating) continue;
    const kiosk::CalibrationStep step = loop.kiosk().calibrationStep();
    if (run.collectedUs < 0 && step == kiosk::CalibrationStep::Solving)
      run.collectedUs = clock.nowUs();
    if (run.solvedUs < 0 && step == kiosk::CalibrationStep::Succeeded) run.solvedUs = clock.nowUs();
  }
  loop.stop();
  run.countdownUs = times.countdownUs;
  run.sessionUs = times.sessionUs;
  run.scoringUs = times.scoringUs;
  run.resultUs = times.resultUs;
  run.graded = loop.counters().graded;
  for (std::size_t s = 0; s < 2; ++s) {
    const SensorCounters c = (*scene)->sensor(s).counters();
    run.dropped += c.dropped;
    run.rendered[s] = c.frames;
    run.taken[s] = loop.counters().framesPerSensor[s];
  }
  run.sessionCost = loop.lastSession().sessionCost;
  run.score = loop.lastSession().score;
  run.rankingCosts = loop.cues().rankingCosts();
  for (const coaching::Cue& c : loop.cues().given())
    run.cues.push_back({c.timeUs, std::string(c.text())});
  return run;
}

// However long the solve and the close take on the machine, no loop time passes meanwhile: the
// calibration is installed at the instant its frames were all in, and the result shown at the
// instant the session ended.
TEST(OfflineRuns, TheLoopsTimeStandsWhileItsWorkersWork) {
  const OfflineRun run = depthSession();
  ASSERT_GE(run.collectedUs, 0) << "the calibration's frames were never all collected";
  ASSERT_GE(run.resultUs, 0) << "the session did not reach its result";
  EXPECT_EQ(run.solvedUs, run.collectedUs) << "the time moved on while the solve was out";
  const kiosk::Timings shown;
  EXPECT_EQ(run.countdownUs - run.solvedUs, shown.calibratedShowUs);
  EXPECT_EQ(run.sessionUs - run.countdownUs, shown.countdownUs);
  EXPECT_EQ(run.resultUs, run.scoringUs) << "the time moved on while the session was closed";
}

// The same performance through the tracker twice: in lockstep (every frame the sensors rendered
// taken and tracked, none dropped), the same instants, frames graded, costs, score and cues (bit
// for bit: nothing in the run depends on the machine's speed).
TEST(OfflineRuns, TwoRunsOfTheDepthPipelineGradeAlike) {
  const OfflineRun a = depthSession();
  const OfflineRun b = depthSession();
  ASSERT_GE(a.resultUs, 0);
  ASSERT_GE(b.resultUs, 0);
  ASSERT_GT(a.graded, 0u);
  for (const OfflineRun* r : {&a, &b}) {
    EXPECT_EQ(r->dropped, 0u);
    for (std::size_t s = 0; s < 2; ++s) EXPECT_EQ(r->taken[s], r->rendered[s]) << "sensor " << s;
  }
  EXPECT_EQ(a.sessionUs, b.sessionUs);
  EXPECT_EQ(a.resultUs, b.resultUs);
  EXPECT_EQ(a.graded, b.graded);
  EXPECT_EQ(a.sessionCost, b.sessionCost);
  EXPECT_EQ(a.score, b.score);
  for (std::size_t j = 0; j < kJointCount; ++j)
    EXPECT_EQ(a.rankingCosts[j], b.rankingCosts[j]) << jointName(j);
  EXPECT_EQ(a.cues, b.cues);
}

// The tracker's live floor from the expert's run (`tandem routines make`): each frame its own
// live cost where the warping path matched it; a frame the path skipped or never reached takes
// the larger of its nearest matched neighbours' (the floor errs towards silence).
TEST(TrackerFloor, AFrameThePathSkippedTakesTheLargerOfItsMatchedNeighbours) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  std::vector<JointCosts> byFrame(6);
  for (JointCosts& c : byFrame) c.fill(kNaN);
  byFrame[1].fill(0.2f);
  byFrame[4].fill(0.1f);
  byFrame[4][index(Joint::KneeLeft)] = 0.5f;
  const std::vector<JointCosts> floor = demo::liveFloorOf(byFrame);
  ASSERT_EQ(floor.size(), 6u);
  const std::size_t knee = index(Joint::KneeLeft), hand = index(Joint::HandRight);
  EXPECT_FLOAT_EQ(floor[0][hand], 0.2f);  // before the first match: its value
  EXPECT_FLOAT_EQ(floor[1][hand], 0.2f);
  EXPECT_FLOAT_EQ(floor[2][hand], 0.2f);  // skipped: the larger neighbour's, per joint
  EXPECT_FLOAT_EQ(floor[3][knee], 0.5f);
  EXPECT_FLOAT_EQ(floor[4][hand], 0.1f);
  EXPECT_FLOAT_EQ(floor[5][knee], 0.5f);  // after the last match: its value
  for (JointCosts& c : byFrame) c.fill(kNaN);
  EXPECT_TRUE(demo::liveFloorOf(byFrame).empty()) << "no frame matched: nothing measured";
}

}  // namespace
}  // namespace tandem::loop
