// The whole kiosk on virtual sensors (SPEC §8, §10): a profile picked with the buttons trains the
// bar curl five times, each visit a virtual person making a smaller mistake than the time before
// (the pose a blend of the exercise done right and its typical mistake: 1, 3/4, 1/2, 1/4, 0 of
// the mistake; equal steps over the mistake's whole range, not tuned to a result). Everything
// goes through the FrameLoop as in the kiosk: two skeleton-level virtual Kinects, calibration,
// voting, grading, the session writer's thread, the roster. After the fifth the result screen's
// trend words say "improving", and the export holds five rows for that profile and routine.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>

#include "demo/demo_run.hpp"
#include "demo/scripted_input.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "loop/virtual_routine.hpp"
#include "store/profile_report_export.hpp"
#include "store/report_export.hpp"
#include "store/roster_watch.hpp"
#include "store/session_writer.hpp"

namespace tandem::loop {
namespace {

constexpr std::int64_t kS = 1'000'000;
using kiosk::Button;
using kiosk::State;

// A person learning an exercise: the start pose until begin(), then the exercise with a share of
// its typical mistake (0: done as the expert shows it), blended pose by pose.
class LearningPerson final : public virt::MotionSource {
 public:
  LearningPerson(std::uint64_t seed, virt::Exercise e)
      : right_(virt::exerciseClip(e, false), virt::PersonVariation::fromSeed(seed)),
        wrong_(virt::exerciseClip(e, true), virt::PersonVariation::fromSeed(seed)) {}
  std::array<Vec3, kJointCount> jointsAt(double seconds) const noexcept override {
    const double start = startS_.load(std::memory_order_relaxed);
    const double t = seconds < start ? 0.0 : seconds - start;
    const float k = mistake_.load(std::memory_order_relaxed);
    return virt::poseJoints(virt::lerp(right_.poseAt(t), wrong_.poseAt(t), k), right_.dimensions());
  }
  const virt::BodyShape& shape() const noexcept override { return right_.shape(); }
  void begin(double atSeconds) noexcept { startS_.store(atSeconds); }
  void standStill() noexcept { startS_.store(1e30); }
  void setMistake(float share) noexcept { mistake_.store(share); }

 private:
  virt::Performance right_, wrong_;
  std::atomic<double> startS_{1e30};
  std::atomic<float> mistake_{1.0f};
};

TEST(KioskTrend, FiveImprovingVisitsReadImprovingAndTheExportHoldsFiveRows) {
  const auto dir = test::scratchDir("trend");
  const std::string path = store::sessionDbPath(dir.string());
  store::Profile ana;
  {
    auto db = store::SessionDb::open(path);
    ASSERT_TRUE(db) << db.error().message;
    ASSERT_TRUE(db->addProfile("Zoe"));  // someone else, listed after Ana
    auto a = db->addProfile("Ana");
    ASSERT_TRUE(a);
    ana = *a;
  }
  auto writer = store::SessionWriter::start(path);
  ASSERT_TRUE(writer) << writer.error().message;
  auto roster = store::RosterWatch::start(path, dir.string());
  ASSERT_TRUE(roster) << roster.error().message;

  // The room: the person and two virtual Kinects (front, left45) at skeleton level.
  SimulatedClock clock;
  const Intrinsics intr = demo::halfResolution(virt::kinectV1Intrinsics());
  auto person = std::make_shared<LearningPerson>(3, virt::Exercise::BarCurl);
  sources::SceneOptions room;
  room.person = 3;
  auto scene = test::demoScene(clock, room, person);
  ASSERT_TRUE(scene) << scene.error().message;
  // The expert's bar curl (the virtual Kinect's canonical person, 8 s: two repetitions) and a
  // second routine, so that the idle screen has a routine step.
  auto curl = virtualRoutine(virt::Exercise::BarCurl, 8.0, intr);
  ASSERT_TRUE(curl) << curl.error().message;
  std::vector<Routine> routines{std::move(*curl), test::standingRoutine("stand", 60)};

  test::InstantScreen screen;
  demo::ScriptedInput script;
  InputPort* inputs[] = {&script};
  test::PersonCue<LearningPerson> cue(*person);
  LoopPorts ports;
  ports.sources = (*scene)->sources();
  ports.screen = &screen;
  ports.inputs = inputs;
  ports.observer = &cue;
  ports.sessions = writer->get();
  ports.roster = roster->get();
  auto created = FrameLoop::create(clock, ports, routines, {});
  ASSERT_TRUE(created) << created.error().message;
  FrameLoop& fl = **created;
  ASSERT_TRUE(fl.start());
  auto runUntil = [&](auto pred, std::int64_t limitUs) {
    const std::int64_t until = clock.nowUs() + limitUs;
    while (!pred() && clock.nowUs() < until) fl.step();
    return pred();
  };
  auto press = [&](std::int64_t afterUs, Button b = Button::Start) {
    script.add(clock.nowUs() + afterUs, b);
  };

  std::vector<float> costs;
  std::vector<int> scores;  // as each visit's result showed them
  const display::ResultScreen* result = nullptr;
  for (int visit = 0; visit < 5; ++visit) {
    // 80 % of the mistake down to none: apart enough that each visit costs clearly less (a
    // mistake near its whole costs about as much at 100 % as at 75 %).
    person->setMistake(0.8f - 0.2f * static_cast<float>(visit));
    ASSERT_TRUE(runUntil([&] { return fl.kiosk().state() == State::Idle; }, 5 * kS));
    ASSERT_EQ(fl.kiosk().idleStep(), kiosk::IdleStep::Profile) << "idle asks who is there";
    // The first visit picks Ana (guest, Ana, Zoe: one next); later ones find her still picked.
    if (visit == 0) press(kS / 2, Button::Next);
    press(kS);          // that's me
    press(3 * kS / 2);  // the bar curl (the routine step's first): go
    ASSERT_TRUE(runUntil([&] { return fl.kiosk().state() == State::Session; }, 40 * kS))
        << "visit " << visit << " stuck in " << kiosk::stateName(fl.kiosk().state());
    EXPECT_EQ(fl.profileId(), ana.id);
    ASSERT_TRUE(runUntil([&] { return fl.kiosk().state() == State::Result; }, 30 * kS));
    ASSERT_TRUE(fl.lastSession().valid);
    costs.push_back(fl.lastSession().sessionCost);
    scores.push_back(fl.lastSession().score);
    EXPECT_EQ(fl.lastSession().score, fl.cues().score()) << "the outcome holds the result's score";
    // The result screen once the writer committed this session and published its trend.
    ASSERT_TRUE(runUntil(
        [&] {
          result = std::get_if<display::ResultScreen>(&fl.currentScreen());
          return (*writer)->committed() == static_cast<std::uint64_t>(visit + 1) && result &&
                 result->costHistory.size() == static_cast<std::size_t>(visit + 1) &&
                 (visit < 4 || result->verdict != display::TrendVerdict::NotEnoughData);
        },
        20 * kS))
        << "visit " << visit << ": the stored trend did not reach the result screen";
    if (visit < 4) press(kS / 2);  // leave the result
  }
  std::printf("session costs %.3f %.3f %.3f %.3f %.3f, slope %.3f per session\n",
              static_cast<double>(costs[0]), static_cast<double>(costs[1]),
              static_cast<double>(costs[2]), static_cast<double>(costs[3]),
              static_cast<double>(costs[4]), static_cast<double>(result->trendSlope));
  EXPECT_TRUE(std::ranges::adjacent_find(costs, std::less_equal<>()) == costs.end())
      << "each visit was not better than the one before";
  EXPECT_EQ(result->verdict, display::TrendVerdict::Improving);
  EXPECT_NE(std::string_view(display::trendWords(result->verdict)).find("improving"),
            std::string_view::npos)
      << display::trendWords(result->verdict);
  EXPECT_LT(result->trendSlope, 0.0f);
  ASSERT_EQ(result->costHistory.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(result->costHistory[i], costs[i]);
  fl.stop();
  EXPECT_EQ((*writer)->dropped(), 0u);
  writer->reset();

  // The export: one file for Ana and the bar curl, five rows under the header.
  auto db = store::SessionDb::open(path, store::SessionDb::Mode::ReadOnly);
  ASSERT_TRUE(db);
  auto out = io::DirFd::open((dir / "export").string(), true);
  ASSERT_TRUE(out);
  auto summary = store::exportReports(*db, *out);
  ASSERT_TRUE(summary) << summary.error().message;
  const std::string file = store::reportFileName(ana, routines[0].id);
  ASSERT_EQ(summary->files, std::vector<std::string>{file});
  EXPECT_EQ(summary->sessions, 5u);
  std::ifstream in(dir / "export" / file);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 6u) << "the header and five sessions";

  // Each visit's repetitions were stored with it, and Ana's report states the trend.
  auto stored = db->sessions(ana.id);
  ASSERT_TRUE(stored);
  ASSERT_EQ(stored->size(), scores.size());
  for (std::size_t i = 0; i < stored->size(); ++i) {
    const store::StoredSession& st = (*stored)[i];
    EXPECT_TRUE(st.record.reps.known()) << "session " << st.id << " stored without repetitions";
    EXPECT_EQ(st.record.reps.target, 2u);
    // Stored as the result showed it (the score is measured above the source's floor, which the
    // stored cost alone does not hold).
    EXPECT_EQ(st.record.score, scores[i]) << "visit " << i;
  }
  const store::RoutineBook book{{routines[0].id, {routines[0].name, fl.cues().stillCost()}}};
  auto report = store::profileReport(*db, ana, book);
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_FALSE(report->routines.empty());
  ASSERT_EQ(report->sessions.size(), scores.size());
  for (std::size_t i = 0; i < scores.size(); ++i)
    EXPECT_EQ(report->sessions[i].score, scores[i]) << "the report's score of visit " << i;
  const std::string words = store::trendSentence(report->routines[0]);
  std::printf("%s\n", words.c_str());
  EXPECT_NE(words.find(": improving over 5 sessions"), std::string::npos) << words;
  // The chart, where EGL is (TANDEM_KEEP_REPORT=DIR keeps the files to look at).
  const char* keep = std::getenv("TANDEM_KEEP_REPORT");
  auto reportDir = io::DirFd::open(keep ? keep : (dir / "report").string(), true);
  ASSERT_TRUE(reportDir);
  auto written = store::writeProfileReport(*report, *reportDir);
  ASSERT_TRUE(written) << written.error().message;
  EXPECT_GE(written->files.size(), 1u);
}

}  // namespace
}  // namespace tandem::loop
