// The data side of the kiosk end to end: a profile trains five times, each session graded by the
// product's grading (core gradeRecording) on a simulated person who lifts the arms a little
// closer to the expert's each visit; the sessions go through the writer thread as the frame loop
// hands them over; the result screen's trend says "improving"; the export holds five rows.

#include <gtest/gtest.h>

#include <algorithm>

#include "core/grading.hpp"
#include "store/progress_screen.hpp"
#include "store/report_export.hpp"
#include "store/session_writer.hpp"
#include "store_fixtures.hpp"
#include "synthetic_person.hpp"

namespace tandem::store {
namespace {

TEST(KioskData, FiveImprovingSessionsReadImprovingAndExportFiveRows) {
  const auto dir = test::scratchDir("kiosk-data");
  const std::string path = sessionDbPath(dir.string());
  Profile ana;
  {
    auto db = SessionDb::open(path);
    ASSERT_TRUE(db);
    auto p = db->addProfile("Ana");
    ASSERT_TRUE(p);
    ana = *p;
  }
  const auto expert = test::perform(test::armRaise, 90);
  auto writer = SessionWriter::start(path);
  ASSERT_TRUE(writer);
  std::vector<float> costs;
  for (int visit = 0; visit < 5; ++visit) {
    // Visit k lifts the arms to (0.1 + 0.15 k) of the expert's raise: a smaller mistake each time,
    // the last still short of the expert's by more than the grading's noise floor, so that each
    // visit is measurably better than the one before (equal costs would be ties, not a trend).
    const float reach = 0.1f + 0.15f * static_cast<float>(visit);
    const test::Motion motion = [reach](float phase) {
      test::PoseAngles a = test::armRaise(phase);
      a.leftArmRaise *= reach;
      a.rightArmRaise *= reach;
      return a;
    };
    const auto user = test::perform(motion, 90, 1.68f);
    auto g = gradeRecording(expert, user);
    ASSERT_TRUE(g) << g.error().message;
    SessionRecord s;
    s.profileId = ana.id;
    SessionRecord::setText(s.routineId, "arm-raise");
    SessionRecord::setText(s.routineHash, "0123abcd");
    s.startUnixMs = 1'765'000'000'000 + visit * 86'400'000LL;
    s.durationS = 3.0f;
    s.sessionCost = g->sessionCost;
    std::copy(g->jointCosts.begin(), g->jointCosts.end(), s.jointCosts.begin());
    std::copy(g->limbScores.begin(), g->limbScores.end(), s.limbScores.begin());
    costs.push_back(g->sessionCost);
    ASSERT_TRUE((*writer)->submit(s));
    (*writer)->drain();
  }
  ASSERT_TRUE(std::ranges::adjacent_find(costs, std::less_equal<>()) == costs.end())
      << "the visits did not improve: " << costs[0] << " " << costs[1] << " " << costs[2] << " "
      << costs[3] << " " << costs[4];

  ProgressSnapshot snap;
  ASSERT_TRUE((*writer)->latestProgress(snap));
  EXPECT_EQ(snap.profileId, ana.id);
  display::ResultScreen screen;
  screen.costHistory.reserve(kTrendHistoryMax);
  showProgress(snap, screen);
  EXPECT_EQ(screen.verdict, display::TrendVerdict::Improving);
  ASSERT_EQ(screen.costHistory.size(), 5u);
  EXPECT_FLOAT_EQ(screen.costHistory.back(), costs.back());
  EXPECT_LT(screen.trendSlope, 0.0f);
  EXPECT_EQ(verdictText(TrendVerdict::Improving), "improving");

  writer->reset();
  auto db = SessionDb::open(path, SessionDb::Mode::ReadOnly);
  ASSERT_TRUE(db);
  auto out = io::DirFd::open((dir / "export").string(), true);
  ASSERT_TRUE(out);
  auto summary = exportReports(*db, *out);
  ASSERT_TRUE(summary) << summary.error().message;
  ASSERT_EQ(summary->files, std::vector<std::string>{"2-Ana-arm-raise.csv"});
  const std::string csv = test::readFile(dir / "export" / "2-Ana-arm-raise.csv");
  EXPECT_EQ(std::ranges::count(csv, '\n'), 6);  // the header and five sessions
}

}  // namespace
}  // namespace tandem::store
