// The whole kiosk end to end on two virtual Kinects (front, left45; skeleton level, and once at
// depth level through body tracking), from idle to
// result through a scripted start press, on a simulated clock (faster than real time) and the
// off-screen renderer at a small size: a correct session and a mistaken one by another virtual
// person than the expert; a sensor vanishing mid-session and coming back.

#include <gtest/gtest.h>

#include <algorithm>
#include <string_view>

#include "core/routine_file.hpp"
#include "demo/demo_run.hpp"
#include "io/binary_file.hpp"
#include "io/sha256.hpp"
#include "kiosk_harness.hpp"
#include "loop/virtual_routine.hpp"
#include "store/session_db.hpp"
#include "display/offscreen_backend.hpp"

namespace tandem::demo {
namespace {

using test::haveEgl;
using test::quickDemo;

// The bar curl's mistake swings the whole arm forward and rocks the trunk (motion.hpp).
constexpr std::string_view kMoved[] = {"left upper arm",
                                       "left forearm",
                                       "left hand",
                                       "right upper arm",
                                       "right forearm",
                                       "right hand",
                                       "left collarbone",
                                       "right collarbone",
                                       "lower spine",
                                       "upper spine",
                                       "neck"};

bool visited(const DemoOutcome& r, kiosk::State s) {
  return std::find(r.states.begin(), r.states.end(), s) != r.states.end();
}

TEST(KioskEndToEnd, AMistakeCostsMoreAndTheResultNamesALimbItMoves) {
  if (!haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  auto good = runDemoSession(quickDemo(false), nullptr);
  auto bad = runDemoSession(quickDemo(true), nullptr);
  ASSERT_TRUE(good) << good.error().message;
  ASSERT_TRUE(bad) << bad.error().message;
  for (const DemoOutcome* r : {&*good, &*bad}) {
    EXPECT_TRUE(r->completed);
    EXPECT_TRUE(visited(*r, kiosk::State::Calibrating));
    EXPECT_TRUE(visited(*r, kiosk::State::Countdown));
    EXPECT_TRUE(visited(*r, kiosk::State::Session));
    EXPECT_TRUE(visited(*r, kiosk::State::Result));
    EXPECT_GT(r->session.frames, 90u);  // seconds of graded frames
  }
  std::printf("correct %.3f (%s), mistake %.3f (%s, %s, %s)\n",
              static_cast<double>(good->session.sessionCost), good->worstLimbs[0].c_str(),
              static_cast<double>(bad->session.sessionCost), bad->worstLimbs[0].c_str(),
              bad->worstLimbs[1].c_str(), bad->worstLimbs[2].c_str());
  EXPECT_GT(bad->session.sessionCost, good->session.sessionCost);
  EXPECT_NE(std::find(std::begin(kMoved), std::end(kMoved), bad->worstLimbs[0]), std::end(kMoved))
      << "worst limb of the mistake: " << bad->worstLimbs[0];
  // The result screen names it (only limbs that were off are named there).
  EXPECT_LT(bad->session.worstScores[0], 0.375f);
}

// The same kiosk on the virtual Kinects' depth images: the loop's body tracker makes the skeletons,
// as it does for a real Kinect. Tracking adds its own error to both people alike, so what is
// asserted is the product's promise: the session completes and the mistake costs more.
TEST(KioskEndToEnd, OnDepthThroughBodyTrackingTheMistakeStillCostsMore) {
  if (!haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  DemoOptions goodOptions = quickDemo(false);
  goodOptions.level = SourceLevel::Depth;
  DemoOptions badOptions = quickDemo(true);
  badOptions.level = SourceLevel::Depth;
  auto good = runDemoSession(goodOptions, nullptr);
  auto bad = runDemoSession(badOptions, nullptr);
  ASSERT_TRUE(good) << good.error().message;
  ASSERT_TRUE(bad) << bad.error().message;
  for (const DemoOutcome* r : {&*good, &*bad}) {
    EXPECT_TRUE(r->completed);
    EXPECT_TRUE(visited(*r, kiosk::State::Result));
    EXPECT_GT(r->session.frames, 90u);
  }
  std::printf("depth: correct %.3f (%s), mistake %.3f (%s)\n",
              static_cast<double>(good->session.sessionCost), good->worstLimbs[0].c_str(),
              static_cast<double>(bad->session.sessionCost), bad->worstLimbs[0].c_str());
  EXPECT_GT(bad->session.sessionCost, good->session.sessionCost);
  EXPECT_NE(std::find(std::begin(kMoved), std::end(kMoved), bad->worstLimbs[0]), std::end(kMoved))
      << "worst limb of the mistake: " << bad->worstLimbs[0];
}

TEST(KioskEndToEnd, ASensorVanishingMidSessionAndReturningDoesNotStopIt) {
  if (!haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  DemoOptions o = quickDemo(false);
  o.vanishSensor = 1;
  o.vanishFromS = 1.0;
  o.vanishUntilS = 3.0;
  auto r = runDemoSession(o, nullptr);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->completed);
  EXPECT_EQ(r->session.sensorsLost & 2u, 2u);
  EXPECT_GE(r->counters.losses[1], 1u);
  EXPECT_TRUE(r->sawLostNotice) << "the session screen did not say the sensor was lost";
  EXPECT_TRUE(r->sawBackNotice) << "the session screen did not say the sensor is back";
  EXPECT_GT(r->framesWhileVanished, 20u) << "fused frames stopped while one sensor was away";
  EXPECT_GT(r->returnedSensorFramesAfter, 20u) << "the returned sensor's frames do not flow again";
  EXPECT_GT(r->fusedAfterReturn, 20u);
  EXPECT_FALSE(std::find(r->states.begin(), r->states.end(), kiosk::State::Message) !=
               r->states.end())
      << "a lost sensor mid-session must not leave the session";
}

// `tandem demo --routine FILE --state DIR --profile NAME`: any routine file, the session stored
// under that profile as the kiosk stores it, and the summary's loop figures.
TEST(KioskEndToEnd, ADemoOnARoutineFileIsStoredUnderItsProfileWithTheLoopsFigures) {
  if (!haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  const auto dir = test::scratchDir("demo-state");
  const std::string file = (dir / "stand.routine").string();
  auto routine = loop::virtualRoutine(virt::Exercise::BarCurl, 8.0,
                                      halfResolution(virt::kinectV1Intrinsics()));
  ASSERT_TRUE(routine) << routine.error().message;
  routine->id = "curl-file";
  const std::vector<std::byte> bytes = encodeRoutine(*routine, io::sha256Hex);
  ASSERT_TRUE(io::writeFileAtomically(file, bytes));
  DemoOptions o = quickDemo(false);
  o.routineFile = file;
  o.stateDir = (dir / "state").string();
  o.profile = "Alice";
  auto r = runDemoSession(o, nullptr);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->completed);
  EXPECT_TRUE(r->stored);
  EXPECT_EQ(r->routineSource, file);
  EXPECT_GT(r->counters.longestStepUs, 0);
  EXPECT_GT(r->counters.watchdogMaxGapUs, 0) << "the demo's watchdog was never fed twice";
  EXPECT_NE(r->summaryJson.find("\"longest_step_ms\":"), std::string::npos);
  EXPECT_NE(r->summaryJson.find("\"watchdog_max_gap_ms\":"), std::string::npos);

  auto db = store::SessionDb::open(store::sessionDbPath(o.stateDir), store::SessionDb::Mode::ReadOnly);
  ASSERT_TRUE(db) << db.error().message;
  auto profiles = db->profiles();
  ASSERT_TRUE(profiles);
  std::int64_t alice = -1;
  for (const auto& p : *profiles)
    if (p.name == "Alice") alice = p.id;
  ASSERT_GE(alice, 0);
  EXPECT_EQ(r->profileId, alice);
  auto stored = db->sessions(alice);
  ASSERT_TRUE(stored) << stored.error().message;
  ASSERT_EQ(stored->size(), 1u);
  EXPECT_EQ((*stored)[0].record.routine(), "curl-file");
  EXPECT_FLOAT_EQ((*stored)[0].record.sessionCost, r->session.sessionCost);
  // The repetitions, in the summary and stored as counted.
  EXPECT_TRUE(r->session.reps.known());
  EXPECT_EQ((*stored)[0].record.reps, r->session.reps);
  EXPECT_NE(r->summaryJson.find("\"reps\":" + std::to_string(r->session.reps.counted)),
            std::string::npos);
  EXPECT_NE(r->summaryJson.find("\"rom\":{\""), std::string::npos) << "the worked angles";
}

}  // namespace
}  // namespace tandem::demo
