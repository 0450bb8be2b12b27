// The profiles, the routines and the technician mode through the whole frame loop (virtual
// sensors, simulated clock, scripted presses): the session stored carries the profile picked with
// the buttons, the idle screen shows the roster and follows a change of it made while the kiosk
// runs, a routine picked with next is readied off the loop, and a take of the technician mode
// lands in the box's routine folder and loads as a routine.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>

#include "alloc_counter.hpp"
#include "demo/demo_run.hpp"
#include "demo/scripted_input.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "routines/library.hpp"
#include "store/roster_watch.hpp"
#include "store/session_writer.hpp"

namespace tandem::loop {
namespace {

constexpr std::int64_t kS = 1'000'000;
using kiosk::Button;
using kiosk::Press;
using kiosk::State;

// The one session the writer stored in the database at `path`, once it has written all it was
// given.
void theOneStoredSession(store::SessionWriter& writer, const std::string& path,
                         store::StoredSession& out) {
  writer.drain();
  auto db = store::SessionDb::open(path, store::SessionDb::Mode::ReadOnly);
  ASSERT_TRUE(db);
  auto stored = db->sessions();
  ASSERT_TRUE(stored) << stored.error().message;
  ASSERT_EQ(stored->size(), 1u);
  out = (*stored)[0];
}

struct Rig {
  SimulatedClock clock;
  std::unique_ptr<sources::Scene> scene;
  test::InstantScreen screen;
  demo::ScriptedInput script;
  InputPort* inputs[1] = {&script};
  std::unique_ptr<test::PersonCue<sources::WaitingPerson>> cue;
  std::unique_ptr<FrameLoop> loop;

  void create(LoopPorts ports, std::span<const Routine> routines, const LoopSettings& settings) {
    auto sc = test::demoScene(clock);
    ASSERT_TRUE(sc) << sc.error().message;
    scene = std::move(*sc);
    cue = std::make_unique<test::PersonCue<sources::WaitingPerson>>(scene->person());
    ports.sources = scene->sources();
    ports.screen = &screen;
    ports.inputs = inputs;
    ports.observer = cue.get();
    auto fl = FrameLoop::create(clock, ports, routines, settings);
    ASSERT_TRUE(fl) << fl.error().message;
    loop = std::move(*fl);
    ASSERT_TRUE(loop->start());
  }
  void press(std::int64_t afterUs, Button b = Button::Start, Press p = Press::Short) {
    script.add(clock.nowUs() + afterUs, b, p);
  }
  // Steps until pred() or `limitUs` of loop time went by; false on the limit.
  template <class Pred>
  bool runUntil(Pred pred, std::int64_t limitUs) {
    const std::int64_t until = clock.nowUs() + limitUs;
    while (!pred()) {
      if (clock.nowUs() >= until) return false;
      loop->step();
    }
    return true;
  }
  const display::IdleScreen* idle() const {
    return std::get_if<display::IdleScreen>(&loop->currentScreen());
  }
};

// The end of a session (a replay of it against the expert: O(N W), seconds for a long routine at
// full width) runs off the loop: the step that ends the session returns with the kiosk scoring
// and the screen saying so; the result follows from the worker, and the session is stored with
// its own length (the scoring not counted).
TEST(KioskProfiles, TheSessionsEndIsScoredOffTheLoopAndStored) {
  const auto dir = test::scratchDir("scoring");
  const std::string path = store::sessionDbPath(dir.string());
  auto writer = store::SessionWriter::start(path);
  ASSERT_TRUE(writer) << writer.error().message;
  std::vector<Routine> routines{test::standingRoutine("stand-long", 5400)};  // 3 minutes
  LoopPorts ports;
  ports.sessions = writer->get();
  LoopSettings settings;
  settings.sessionLimitUs = 8 * kS;
  Rig rig;
  rig.create(ports, routines, settings);
  FrameLoop& fl = *rig.loop;
  rig.press(kS / 2);
  ASSERT_TRUE(rig.runUntil([&] { return fl.kiosk().state() == State::Session; }, 60 * kS))
      << "stuck in " << kiosk::stateName(fl.kiosk().state());
  ASSERT_TRUE(rig.runUntil([&] { return fl.kiosk().state() != State::Session; }, 20 * kS));
  EXPECT_EQ(fl.kiosk().state(), State::Scoring) << "the session was scored on the loop";
  const auto* scoring = std::get_if<display::MessageScreen>(&fl.currentScreen());
  ASSERT_NE(scoring, nullptr);
  EXPECT_NE(scoring->title.find("Scoring"), std::string::npos) << scoring->title;
  EXPECT_EQ((*writer)->committed(), 0u);

  ASSERT_TRUE(rig.runUntil([&] { return fl.kiosk().state() == State::Result; }, 60 * kS));
  ASSERT_TRUE(fl.lastSession().valid);
  EXPECT_GT(fl.lastSession().frames, 200u);
  EXPECT_TRUE(std::isfinite(fl.lastSession().sessionCost));
  EXPECT_GT(fl.counters().longestStepUs, 0);
  store::StoredSession stored;
  ASSERT_NO_FATAL_FAILURE(theOneStoredSession(**writer, path, stored));
  EXPECT_FLOAT_EQ(stored.record.sessionCost, fl.lastSession().sessionCost);
  EXPECT_NEAR(stored.record.durationS, 8.0f, 0.2f);
}

TEST(KioskProfiles, TheStoredSessionCarriesTheProfilePickedWithTheButtons) {
  const auto dir = test::scratchDir("profiles");
  const std::string path = store::sessionDbPath(dir.string());
  std::int64_t ben = 0;
  {
    auto db = store::SessionDb::open(path);
    ASSERT_TRUE(db) << db.error().message;
    ASSERT_TRUE(db->addProfile("Ana"));
    auto b = db->addProfile("Ben");
    ASSERT_TRUE(b);
    ben = b->id;
  }
  auto writer = store::SessionWriter::start(path);
  ASSERT_TRUE(writer) << writer.error().message;
  auto roster = store::RosterWatch::start(path, dir.string());
  ASSERT_TRUE(roster) << roster.error().message;

  std::vector<Routine> routines{test::standingRoutine("stand-a", 45),
                                test::standingRoutine("stand-b", 45)};
  LoopPorts ports;
  ports.sessions = writer->get();
  ports.roster = roster->get();
  LoopSettings settings;
  Rig rig;
  rig.create(ports, routines, settings);
  FrameLoop& fl = *rig.loop;

  // Idle asks who is there: the roster, the guest picked.
  ASSERT_TRUE(rig.runUntil([&] { return rig.screen.shown > 0 && rig.idle() != nullptr; }, kS));
  EXPECT_TRUE(rig.idle()->askProfile);
  EXPECT_EQ(rig.idle()->profiles, (std::vector<std::string>{"Guest", "Ana", "Ben"}));
  EXPECT_EQ(fl.profileId(), store::kGuestProfileId);

  // next, next: Ben; start: that's me; next: the second routine; start: go.
  rig.press(kS / 2, Button::Next);
  rig.press(kS, Button::Next);
  rig.press(3 * kS / 2);
  ASSERT_TRUE(
      rig.runUntil([&] { return fl.kiosk().idleStep() == kiosk::IdleStep::Routine; }, 3 * kS));
  rig.loop->step();
  ASSERT_NE(rig.idle(), nullptr);
  EXPECT_FALSE(rig.idle()->askProfile);
  EXPECT_EQ(rig.idle()->userName, "Ben");
  EXPECT_EQ(fl.profileId(), ben);
  rig.press(kS / 2, Button::Next);
  rig.press(kS);
  ASSERT_TRUE(rig.runUntil([&] { return fl.kiosk().state() == State::Result; }, 60 * kS))
      << "stuck in " << kiosk::stateName(fl.kiosk().state());
  ASSERT_TRUE(fl.lastSession().valid);
  store::StoredSession stored;
  ASSERT_NO_FATAL_FAILURE(theOneStoredSession(**writer, path, stored));
  EXPECT_EQ(stored.record.profileId, ben);
  EXPECT_EQ(stored.record.routine(), "stand-b");
  EXPECT_FLOAT_EQ(stored.record.sessionCost, fl.lastSession().sessionCost);

  // The pick is kept in the state folder for the next start.
  (*roster)->reloadNow();
  EXPECT_EQ(store::readLastProfile(dir.string()), ben);

  // A technician adds a profile while the kiosk runs: the idle screen shows it within the
  // watcher's poll, and Ben stays picked although his place in the list moved.
  {
    auto rw = store::SessionDb::open(path);
    ASSERT_TRUE(rw);
    ASSERT_TRUE(rw->addProfile("Al"));
  }
  (*roster)->reloadNow();
  ASSERT_TRUE(
      rig.runUntil([&] { return rig.idle() && rig.idle()->profiles.size() == 4; }, 40 * kS));
  EXPECT_EQ(rig.idle()->profiles, (std::vector<std::string>{"Guest", "Al", "Ana", "Ben"}));
  EXPECT_EQ(fl.kiosk().profile(), 3u);
  EXPECT_EQ(fl.profileId(), ben);
  EXPECT_EQ(rig.idle()->profile, 3u);
  fl.stop();
}

TEST(KioskProfiles, TheLastPickIsTheFirstPickAfterARestart) {
  const auto dir = test::scratchDir("restart");
  const std::string path = store::sessionDbPath(dir.string());
  std::int64_t ana = 0;
  {
    auto db = store::SessionDb::open(path);
    ASSERT_TRUE(db);
    ana = db->addProfile("Ana")->id;
  }
  std::ofstream(dir / std::string(store::kLastProfileFile)) << ana << "\n";
  auto roster = store::RosterWatch::start(path, dir.string());
  ASSERT_TRUE(roster);
  std::vector<Routine> routines{test::standingRoutine("stand-a", 45)};
  LoopPorts ports;
  ports.roster = roster->get();
  LoopSettings settings;
  settings.nextButton = false;  // a resident's box: one start button
  Rig rig;
  rig.create(ports, routines, settings);
  EXPECT_EQ(rig.loop->profileId(), ana);
  ASSERT_TRUE(rig.runUntil([&] { return rig.screen.shown > 0; }, kS));
  ASSERT_NE(rig.idle(), nullptr);
  EXPECT_FALSE(rig.idle()->askProfile) << "with one button the idle screen asks nothing";
  EXPECT_EQ(rig.idle()->userName, "Ana");
  rig.loop->stop();
}

TEST(KioskProfiles, PickingAndARosterChangeAllocateNothingOnTheLoop) {
  if (!test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  const auto dir = test::scratchDir("profiles-alloc");
  const std::string path = store::sessionDbPath(dir.string());
  auto db = store::SessionDb::open(path);
  ASSERT_TRUE(db);
  ASSERT_TRUE(db->addProfile("Ana"));
  ASSERT_TRUE(db->addProfile("Ben"));
  auto roster = store::RosterWatch::start(path, "");
  ASSERT_TRUE(roster);
  std::vector<Routine> routines{test::standingRoutine("stand-a", 45),
                                test::standingRoutine("stand-b", 45)};
  LoopPorts ports;
  ports.roster = roster->get();
  Rig rig;
  rig.create(ports, routines, {});
  rig.press(kS / 2, Button::Next);
  ASSERT_TRUE(rig.runUntil([&] { return rig.loop->kiosk().profile() == 1; }, 2 * kS));
  // A profile added while the kiosk runs: the loop takes it within the counted frames.
  ASSERT_TRUE(db->addProfile("Cy"));
  (*roster)->reloadNow();
  for (std::int64_t t : {kS / 2, kS, 3 * kS / 2}) rig.press(t, Button::Next);
  rig.press(2 * kS);                    // that's me
  rig.press(5 * kS / 2, Button::Next);  // the second routine
  const std::uint64_t shown0 = rig.screen.shown;
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    const std::int64_t until = rig.clock.nowUs() + 3 * kS;
    while (rig.clock.nowUs() < until) rig.loop->step();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(rig.screen.shown, shown0 + 60);
  ASSERT_NE(rig.idle(), nullptr);
  EXPECT_EQ(rig.idle()->profiles.size(), 4u) << "the new profile did not arrive";
  EXPECT_EQ(rig.loop->kiosk().idleStep(), kiosk::IdleStep::Routine);
  EXPECT_EQ(rig.loop->kiosk().selected(), 1u);
  EXPECT_EQ(rig.idle()->userName, "Guest") << "three nexts from Ana over four names";
  rig.loop->stop();
}

// A routine picked with next is readied off the loop: the grader's hold search over the
// expert (about 20 ms for a 3-minute routine, SPEC §11) is handed to the grading worker by the
// step that takes the press, which returns with the kiosk waiting for the grader; the worker's
// answer, on a later step, makes it ready, and a session then begins on the routine picked.
TEST(KioskRoutines, TheRoutinePickedWithNextIsReadiedOffTheLoop) {
  std::vector<Routine> routines{test::standingRoutine("stand-short", 45),
                                test::standingRoutine("stand-long", 5400)};
  Rig rig;
  rig.create({}, routines, {});
  FrameLoop& fl = *rig.loop;
  ASSERT_TRUE(rig.runUntil([&] { return fl.kiosk().graderReady(); }, 5 * kS))
      << "the first routine was never readied";
  ASSERT_EQ(fl.kiosk().idleStep(), kiosk::IdleStep::Routine) << "no roster: next picks routines";
  rig.press(kS / 2, Button::Next);
  ASSERT_TRUE(rig.runUntil([&] { return fl.kiosk().selected() == 1u; }, 2 * kS));
  EXPECT_FALSE(fl.kiosk().graderReady())
      << "the step that took the press returned with the hold search done: it ran on the loop";
  // The worker's answer arrives in real time, however fast the simulated clock runs.
  const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fl.kiosk().graderReady() && std::chrono::steady_clock::now() < giveUp) fl.step();
  ASSERT_TRUE(fl.kiosk().graderReady()) << "the worker never handed the grader back";
  rig.press(kS / 2);
  ASSERT_TRUE(rig.runUntil([&] { return fl.kiosk().state() == State::Session; }, 30 * kS))
      << "stuck in " << kiosk::stateName(fl.kiosk().state());
  EXPECT_EQ(fl.kiosk().selected(), 1u);
  fl.stop();
}

TEST(KioskTechnician, ATakeLandsInTheBoxsLibraryAndLoads) {
  const auto dir = test::scratchDir("technician");
  const auto folder = dir / "routines";
  std::vector<Routine> routines{test::standingRoutine("stand-a", 45)};
  LoopSettings settings;
  settings.recordFolder = folder.string();
  Rig rig;
  rig.create({}, routines, settings);
  FrameLoop& fl = *rig.loop;

  // Long calibrate: technician mode; start: (calibration, as the box is new, then) countdown.
  rig.press(kS / 2, Button::Calibrate, Press::Long);
  rig.press(kS);
  ASSERT_TRUE(rig.runUntil(
      [&] {
        return fl.kiosk().state() == State::Technician &&
               fl.kiosk().recordStep() == kiosk::RecordStep::Recording;
      },
      60 * kS))
      << "stuck in " << kiosk::stateName(fl.kiosk().state());
  // The expert stands still for the first second (the take's body frame), then moves; two steps
  // marked with next, stopped with start 3.5 s into the take.
  rig.press(3 * kS / 2, Button::Next);
  rig.press(5 * kS / 2, Button::Next);
  rig.press(7 * kS / 2);
  const std::int64_t moveAt = rig.clock.nowUs() + kS;
  ASSERT_TRUE(rig.runUntil([&] { return rig.clock.nowUs() >= moveAt; }, 2 * kS));
  rig.scene->person().begin(static_cast<double>(rig.clock.nowUs()) * 1e-6);
  ASSERT_TRUE(rig.runUntil(
      [&] {
        const auto s = fl.kiosk().recordStep();
        return s == kiosk::RecordStep::Saved || s == kiosk::RecordStep::Failed;
      },
      30 * kS));
  const SavedTake& take = fl.lastTake();
  ASSERT_TRUE(take.ok) << take.where.data();
  EXPECT_EQ(fl.kiosk().stepsMarked(), 2u);
  EXPECT_EQ(std::string_view(take.name.data()).substr(0, 9), "Recorded ");
  EXPECT_EQ(take.steps, 3u);
  EXPECT_NEAR(take.seconds, 3.5, 0.2);

  // The screen says where it went.
  rig.loop->step();
  const auto* msg = std::get_if<display::MessageScreen>(&fl.currentScreen());
  ASSERT_NE(msg, nullptr);
  EXPECT_NE(msg->title.find(take.name.data()), std::string::npos) << msg->title;
  EXPECT_NE(msg->lines[0].find(folder.string()), std::string::npos) << msg->lines[0];

  // The box's library loads it: a routine of the take's length and steps.
  const routines::Library lib = routines::loadLibrary({folder});
  EXPECT_TRUE(lib.refused.empty());
  ASSERT_EQ(lib.routines.size(), 1u);
  const Routine& r = lib.routines[0].routine;
  EXPECT_EQ(lib.routines[0].path.string(), std::string(take.where.data()));
  EXPECT_EQ(r.name, take.name.data());
  EXPECT_EQ(r.steps.size(), 3u);
  EXPECT_EQ(r.frames.size(), take.frames);
  EXPECT_NEAR(static_cast<double>(r.frames.size()), 3.5 * 30, 6);
  EXPECT_EQ(r.author, "technician");
  // A second take the same minute does not replace the first.
  rig.press(kS / 2);  // back to idle
  rig.press(kS, Button::Calibrate, Press::Long);
  rig.press(3 * kS / 2);
  ASSERT_TRUE(rig.runUntil([&] { return fl.kiosk().recordStep() == kiosk::RecordStep::Recording; },
                           20 * kS));
  rig.press(2 * kS);
  ASSERT_TRUE(
      rig.runUntil([&] { return fl.kiosk().recordStep() == kiosk::RecordStep::Saved; }, 20 * kS));
  EXPECT_EQ(routines::loadLibrary({folder}).routines.size(), 2u);
  fl.stop();
}

}  // namespace
}  // namespace tandem::loop
