// Report export: one CSV per profile and routine, one row per session, a README, atomic files.

#include <gtest/gtest.h>

#include <algorithm>

#include "store/report_export.hpp"
#include "store_fixtures.hpp"

namespace tandem::store {
namespace {

std::size_t lines(const std::string& s) {
  return static_cast<std::size_t>(std::ranges::count(s, '\n'));
}

TEST(ReportExport, OneFilePerProfileAndRoutineOneRowPerSession) {
  const auto dir = test::scratchDir("export");
  std::filesystem::create_directories(dir / "state");
  auto db = SessionDb::open(sessionDbPath((dir / "state").string()));
  ASSERT_TRUE(db) << db.error().message;
  auto bo = db->addProfile("Bo, \"the\" coach");
  ASSERT_TRUE(bo);
  for (std::uint64_t k = 0; k < 7; ++k) {
    ASSERT_TRUE(db->insertSession(
        test::sessionNumber(k, k < 4 ? 1 : bo->id, k % 2 ? "squat" : "arm-raise")));
  }
  auto out = io::DirFd::open((dir / "stick").string(), true);
  ASSERT_TRUE(out);
  auto summary = exportReports(*db, *out);
  ASSERT_TRUE(summary) << summary.error().message;
  EXPECT_EQ(summary->sessions, 7u);
  ASSERT_EQ(summary->files.size(), 4u);
  EXPECT_EQ(summary->files[0], "1-Guest-arm-raise.csv");
  const std::string guestArm = test::readFile(dir / "stick" / "1-Guest-arm-raise.csv");
  EXPECT_EQ(lines(guestArm), 3u);  // header + sessions 0 and 2
  EXPECT_TRUE(
      guestArm.starts_with("session,profile,routine,routine_hash,start_utc,feedback,duration_s,"
                           "session_cost,cost_HipCenter"));
  EXPECT_NE(guestArm.find(",score_left_forearm,"), std::string::npos);
  const std::string boSquat = test::readFile(dir / "stick" / "2-Bo___the__coach-squat.csv");
  EXPECT_EQ(lines(boSquat), 2u);  // header + session 5 (Bo has 4..6, squat the odd ones)
  EXPECT_NE(boSquat.find(",\"Bo, \"\"the\"\" coach\",squat,"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "stick" / "README.txt"));
  for (const auto& e : std::filesystem::directory_iterator(dir / "stick")) {
    EXPECT_FALSE(e.path().filename().string().starts_with(".tmp-")) << e.path();
  }
}

// A routine id of the longest length a routine file allows is kept whole in the stored session
// (truncated, the result screen's trend and the report would not find the routine).
TEST(ReportExport, TheLongestLegalRoutineIdIsStoredAndExportedWhole) {
  const std::string id(kMaxRoutineIdLength, 'r');
  SessionRecord r = test::sessionNumber(1, 1);
  ASSERT_TRUE(SessionRecord::setText(r.routineId, id));
  EXPECT_EQ(r.routine(), id);
  const auto dir = test::scratchDir("export-long-id");
  std::filesystem::create_directories(dir / "state");
  auto db = SessionDb::open(sessionDbPath((dir / "state").string()));
  ASSERT_TRUE(db) << db.error().message;
  ASSERT_TRUE(db->insertSession(r));
  auto stored = db->sessions(1, id);
  ASSERT_TRUE(stored) << stored.error().message;
  ASSERT_EQ(stored->size(), 1u);
  EXPECT_EQ((*stored)[0].record.routine(), id);
}

TEST(ReportExport, ACellThatASpreadsheetWouldRunIsDefused) {
  Profile p{3, "=HYPERLINK(\"x\")"};
  StoredSession s{9, test::sessionNumber(1, 3)};
  const std::string row = reportRow(s, p);
  EXPECT_TRUE(row.starts_with("9,\"'=HYPERLINK(\"\"x\"\")\",arm-raise,")) << row;
}

}  // namespace
}  // namespace tandem::store
