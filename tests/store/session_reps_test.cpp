// Repetitions and range of motion in the store (SPEC §8): the schema 1 -> 2 -> 3 migrations keep
// an old database's sessions, the new columns (the ranges per repetition among them) round-trip
// and are validated, the export's CSV has them, and the profile report states the trend and
// writes its chart.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "display/offscreen_backend.hpp"
#include "io/atomic_file.hpp"
#include "store/profile_report.hpp"
#include "store/profile_report_export.hpp"
#include "store/report_export.hpp"
#include "store/session_db.hpp"
#include "store/session_row.hpp"
#include "store_fixtures.hpp"

namespace tandem::store {
namespace {

// A database as firmware with schema 1 left it: its tables, a profile and two sessions.
void writeSchemaOneDatabase(const std::string& path) {
  test::runSql(
      path,
      "CREATE TABLE profiles(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE COLLATE "
      "NOCASE, created_ms INTEGER NOT NULL);"
      "INSERT INTO profiles(id, name, created_ms) VALUES(1, 'Guest', 0);"
      "INSERT INTO profiles(id, name, created_ms) VALUES(2, 'Ana', 5);"
      "CREATE TABLE sessions(id INTEGER PRIMARY KEY, profile_id INTEGER NOT NULL REFERENCES "
      "profiles(id), routine_id TEXT NOT NULL, routine_hash TEXT NOT NULL, start_ms INTEGER "
      "NOT NULL, feedback INTEGER NOT NULL, duration_s REAL NOT NULL, session_cost REAL NOT "
      "NULL, joint_costs BLOB NOT NULL, limb_scores BLOB NOT NULL);"
      "CREATE INDEX sessions_by_profile_routine ON sessions(profile_id, routine_id, "
      "start_ms);"
      "INSERT INTO sessions VALUES(1, 2, 'bar-curl', 'h', 1765000000000, 1, 30.0, 4.5, "
      "zeroblob(80), zeroblob(76));"
      "INSERT INTO sessions VALUES(2, 2, 'bar-curl', 'h', 1765000060000, 1, 31.0, 3.5, "
      "zeroblob(80), zeroblob(76));"
      "PRAGMA user_version = 1;");
}

SessionReps curlReps(std::uint32_t counted, float reached) {
  SessionReps r;
  r.counted = counted;
  r.target = 2;
  const auto elbowL = static_cast<std::size_t>(MotionAngle::ElbowFlexionLeft);
  const auto elbowR = static_cast<std::size_t>(MotionAngle::ElbowFlexionRight);
  r.reached[elbowL] = reached;
  r.rangeTarget[elbowL] = 120.0f;
  r.reached[elbowR] = reached - 3.0f;
  r.rangeTarget[elbowR] = 118.0f;
  r.mainAngle = static_cast<std::uint8_t>(elbowL);
  // Each repetition's ranges: the last reaches `reached`, the ones before 2 degrees less each.
  r.kept = counted;
  for (std::uint32_t k = 0; k < counted; ++k) {
    r.perRepetition[k] = undefinedAngles();
    r.perRepetition[k][elbowL] = reached - 2.0f * static_cast<float>(counted - 1 - k);
    r.perRepetition[k][elbowR] = r.perRepetition[k][elbowL] - 3.0f;
  }
  return r;
}

TEST(SessionReps, AnOldDatabaseOpensReadOnlyAsItIsThenMigratesKeepingItsSessions) {
  const auto dir = test::scratchDir("reps-migrate");
  const std::string path = sessionDbPath(dir.string());
  writeSchemaOneDatabase(path);
  {  // `tandem export` before the kiosk upgraded it: read as it is, repetitions unknown
    auto ro = SessionDb::open(path, SessionDb::Mode::ReadOnly);
    ASSERT_TRUE(ro) << ro.error().message;
    EXPECT_EQ(ro->schemaVersion(), 1);
    auto s = ro->sessions();
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->size(), 2u);
    EXPECT_FALSE((*s)[0].record.reps.known());
  }
  auto db = SessionDb::open(path);
  ASSERT_TRUE(db) << db.error().message;
  EXPECT_EQ(db->schemaVersion(), kSchemaVersion);
  auto old = db->sessions();
  ASSERT_TRUE(old) << old.error().message;
  ASSERT_EQ(old->size(), 2u);
  EXPECT_EQ((*old)[0].record.routine(), "bar-curl");
  EXPECT_FLOAT_EQ((*old)[1].record.sessionCost, 3.5f);
  EXPECT_FALSE((*old)[1].record.reps.known()) << "stored before repetitions were counted";
  EXPECT_EQ(db->profiles()->size(), 2u);

  SessionRecord fresh = test::sessionNumber(3, 2, "bar-curl");
  fresh.reps = curlReps(2, 112.5f);
  auto id = db->insertSession(fresh);
  ASSERT_TRUE(id) << id.error().message;
  auto all = db->sessions(2);
  ASSERT_TRUE(all) << all.error().message;
  ASSERT_EQ(all->size(), 3u);
  const SessionRecord& back = all->back().record;
  EXPECT_EQ(back, fresh) << "repetitions and ranges read back as stored";
  EXPECT_EQ(back.reps.counted, 2u);
  EXPECT_FLOAT_EQ(back.reps.reached[0], 112.5f);
  EXPECT_TRUE(std::isnan(back.reps.reached[static_cast<std::size_t>(MotionAngle::TrunkLean)]));
  ASSERT_EQ(back.reps.kept, 2u);
  EXPECT_FLOAT_EQ(back.reps.perRepetition[0][0], 110.5f);
  EXPECT_FLOAT_EQ(back.reps.perRepetition[1][0], 112.5f);
  EXPECT_FLOAT_EQ(back.reps.perRepetition[1][1], 109.5f);
}

// A database as firmware with schema 2 left it: schema 1's, its repetition columns, and a
// session with its count and mean ranges.
void writeSchemaTwoDatabase(const std::string& path, const SessionReps& reps) {
  writeSchemaOneDatabase(path);
  test::runSql(path,
               "ALTER TABLE sessions ADD COLUMN reps INTEGER;"
               "ALTER TABLE sessions ADD COLUMN reps_target INTEGER;"
               "ALTER TABLE sessions ADD COLUMN rom_reached BLOB;"
               "ALTER TABLE sessions ADD COLUMN rom_target BLOB;"
               "ALTER TABLE sessions ADD COLUMN rom_main INTEGER;"
               "PRAGMA user_version = 2;");
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db,
                               "INSERT INTO sessions VALUES(3, 2, 'bar-curl', 'h', 1765000120000, "
                               "1, 32.0, 3.0, zeroblob(80), zeroblob(76), ?, ?, ?, ?, ?);",
                               -1, &st, nullptr),
            SQLITE_OK)
      << sqlite3_errmsg(db);
  const auto reached = encodeFloats(reps.reached);
  const auto target = encodeFloats(reps.rangeTarget);
  sqlite3_bind_int64(st, 1, reps.counted);
  sqlite3_bind_int64(st, 2, reps.target);
  sqlite3_bind_blob(st, 3, reached.data(), static_cast<int>(reached.size()), SQLITE_TRANSIENT);
  sqlite3_bind_blob(st, 4, target.data(), static_cast<int>(target.size()), SQLITE_TRANSIENT);
  sqlite3_bind_int(st, 5, reps.mainAngle);
  EXPECT_EQ(sqlite3_step(st), SQLITE_DONE) << sqlite3_errmsg(db);
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST(SessionReps, ASchemaTwoDatabaseKeepsItsRangesAndGainsThoseOfEachRepetition) {
  const auto dir = test::scratchDir("reps-migrate-2");
  const std::string path = sessionDbPath(dir.string());
  SessionReps before = curlReps(2, 100.0f);
  before.kept = 0;  // schema 2 kept no range per repetition
  writeSchemaTwoDatabase(path, before);
  {  // read as it is
    auto ro = SessionDb::open(path, SessionDb::Mode::ReadOnly);
    ASSERT_TRUE(ro) << ro.error().message;
    EXPECT_EQ(ro->schemaVersion(), 2);
    auto s = ro->sessions();
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->size(), 3u);
    EXPECT_EQ(s->back().record.reps, before);
  }
  auto db = SessionDb::open(path);
  ASSERT_TRUE(db) << db.error().message;
  EXPECT_EQ(db->schemaVersion(), kSchemaVersion);
  auto old = db->sessions();
  ASSERT_TRUE(old) << old.error().message;
  ASSERT_EQ(old->size(), 3u);
  EXPECT_EQ(old->back().record.reps, before) << "the count and mean ranges kept, none per repetition";
  EXPECT_EQ(old->back().record.reps.repetitions().size(), 0u);
  SessionRecord fresh = test::sessionNumber(4, 2, "bar-curl");
  fresh.reps = curlReps(3, 104.0f);
  ASSERT_TRUE(db->insertSession(fresh));
  auto all = db->sessions(2);
  ASSERT_TRUE(all) << all.error().message;
  EXPECT_EQ(all->back().record, fresh);
  ASSERT_EQ(all->back().record.reps.repetitions().size(), 3u);
  EXPECT_FLOAT_EQ(all->back().record.reps.repetitions()[0][0], 100.0f);
}

TEST(SessionReps, TheDecoderRefusesNonsense) {
  const SessionRecord good = test::sessionNumber(5);
  const SessionReps reps = curlReps(1, 100);
  const auto reached = encodeFloats(reps.reached);
  const auto target = encodeFloats(reps.rangeTarget);
  const auto perRepetition = encodeFloats(reps.perRepetition[0]);
  test::SessionRowBlobs blobs;
  SessionRow row = test::schemaOneRow(good, blobs);
  row.reps = 1;
  row.repsTarget = 2;
  row.romReached = reached;
  row.romTarget = target;
  row.romMain = 0;
  row.romPerRepetition = perRepetition;
  ASSERT_TRUE(decodeSessionRow(row));
  EXPECT_EQ(decodeSessionRow(row)->reps.kept, 1u);
  SessionRow bad = row;
  bad.repsTarget.reset();
  EXPECT_EQ(decodeSessionRow(bad).error().message,
            "session row 7: reps and reps_target are not both given");
  bad = row;
  bad.reps = -1;
  EXPECT_FALSE(decodeSessionRow(bad));
  bad = row;
  bad.repsTarget = 0;
  EXPECT_FALSE(decodeSessionRow(bad));
  bad = row;
  bad.romTarget = {};
  EXPECT_FALSE(decodeSessionRow(bad));
  bad = row;
  bad.romMain = 12;
  EXPECT_FALSE(decodeSessionRow(bad));
  const auto reachedOnly = encodeFloats(undefinedAngles());
  bad = row;
  bad.romTarget = reachedOnly;  // a range without its target
  EXPECT_FALSE(decodeSessionRow(bad));
  bad = row;
  bad.romPerRepetition = std::span(perRepetition).first(7);  // not whole repetitions
  EXPECT_FALSE(decodeSessionRow(bad));
  std::vector<std::byte> two = perRepetition;
  two.insert(two.end(), perRepetition.begin(), perRepetition.end());
  bad = row;
  bad.romPerRepetition = two;  // more ranges than repetitions counted
  EXPECT_EQ(decodeSessionRow(bad).error().message,
            "session row 7: rom_per_repetition is not the ranges of counted repetitions");
  MotionAngles notWorked = reps.perRepetition[0];
  notWorked[static_cast<std::size_t>(MotionAngle::TrunkLean)] = 10.0f;
  const auto withoutTarget = encodeFloats(notWorked);
  bad = row;
  bad.romPerRepetition = withoutTarget;
  EXPECT_FALSE(decodeSessionRow(bad));
  MotionAngles huge = reps.perRepetition[0];
  huge[0] = 400.0f;
  const auto outside = encodeFloats(huge);
  bad = row;
  bad.romPerRepetition = outside;
  EXPECT_FALSE(decodeSessionRow(bad));
}

TEST(SessionReps, TheExportsCsvHasTheRepetitionsAndTheRanges) {
  const std::string header = reportHeader();
  EXPECT_NE(header.find(",reps,reps_target,rom_left_elbow_flexion_reached,"
                        "rom_left_elbow_flexion_target,"),
            std::string::npos);
  StoredSession s{4, test::sessionNumber(4)};
  s.record.reps = curlReps(2, 110);
  const std::string row = reportRow(s, Profile{1, "Guest"});
  EXPECT_NE(row.find(",2,2,110,120,107,118,,"), std::string::npos) << row;
  EXPECT_NE(header.find(",rom_left_elbow_flexion_per_repetition,rom_right_elbow_flexion_per_"
                        "repetition,"),
            std::string::npos);
  EXPECT_NE(row.find(",108;110,105;107,,"), std::string::npos)
      << "each repetition's range, in order: " << row;
  StoredSession old{5, test::sessionNumber(5)};
  const std::string oldRow = reportRow(old, Profile{1, "Guest"});
  EXPECT_NE(oldRow.find(std::string(2 + 3 * kMotionAngleCount, ',') + "\r\n"), std::string::npos)
      << "a session without repetitions has empty cells: " << oldRow;
}

// Five visits of one profile, each better than the one before (costs falling, more reached).
std::string fiveImprovingVisits(const std::filesystem::path& dir, Profile& ana) {
  const std::string path = sessionDbPath(dir.string());
  auto db = SessionDb::open(path);
  EXPECT_TRUE(db);
  ana = *db->addProfile("Ana");
  for (std::uint32_t v = 0; v < 5; ++v) {
    SessionRecord s = test::sessionNumber(v, ana.id, "bar-curl");
    s.sessionCost = 9.0f - 1.5f * static_cast<float>(v);
    s.reps = curlReps(v < 2 ? 1 : 2, 80.0f + 10.0f * static_cast<float>(v));
    EXPECT_TRUE(db->insertSession(s));
  }
  return path;
}

TEST(ProfileReport, FiveImprovingVisitsReadImprovingWithScoresRepetitionsAndRanges) {
  const auto dir = test::scratchDir("report-five");
  Profile ana;
  const std::string path = fiveImprovingVisits(dir, ana);
  auto db = SessionDb::open(path, SessionDb::Mode::ReadOnly);
  ASSERT_TRUE(db);
  // A still cost that puts the visits' costs (9 down to 3) across the score's range, 0 to 85.
  const RoutineBook book{{"bar-curl", {"Bar curl", 30.0f}}};
  auto report = profileReport(*db, ana, book);
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_EQ(report->routines.size(), 1u);
  const RoutineTrend& t = report->routines[0];
  EXPECT_EQ(t.progress.verdict, TrendVerdict::Improving);
  const std::string words = trendSentence(t);
  EXPECT_EQ(words.rfind("Bar curl: improving over 5 sessions, score ", 0), 0u) << words;
  EXPECT_NE(words.find(" (Mann-Kendall p = 0.027, Sen's slope -1.50 cost per session)"),
            std::string::npos)
      << words;
  ASSERT_TRUE(report->sessions.front().score);
  EXPECT_LT(*report->sessions.front().score, *report->sessions.back().score);

  const std::string csv = profileReportCsv(*report);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6) << csv;  // header and five rows
  EXPECT_NE(csv.find(",Ana,Bar curl,"), std::string::npos);
  EXPECT_NE(csv.find(",2,2,120.0,120.0,117.0,118.0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(words), std::string::npos) << "the trend on the routine's last row";
  EXPECT_EQ(profileReportStem(ana), std::to_string(ana.id) + "-Ana-report");
  EXPECT_TRUE(findProfile(*db, "ana"));
  EXPECT_FALSE(findProfile(*db, "Bob"));
}

TEST(ProfileReport, WritesTheCsvAndTheChartOfEachProfileWithSessions) {
  if (!display::OffscreenBackend::create({64, 64})) GTEST_SKIP() << "no off-screen EGL here";
  const auto dir = test::scratchDir("report-files");
  Profile ana;
  const std::string path = fiveImprovingVisits(dir, ana);
  auto db = SessionDb::open(path, SessionDb::Mode::ReadOnly);
  ASSERT_TRUE(db);
  const RoutineBook book{{"bar-curl", {"Bar curl", 12.0f}}};
  auto out = io::DirFd::open((dir / "out").string(), true);
  ASSERT_TRUE(out);
  auto written = writeProfileReports(*db, book, *out, {}, 1);
  ASSERT_TRUE(written) << written.error().message;
  EXPECT_TRUE(written->chartProblem.empty()) << written->chartProblem;
  EXPECT_EQ(written->profiles, 1u) << "the guest has no session: no report";
  const std::string stem = profileReportStem(ana);
  ASSERT_EQ(written->files, (std::vector<std::string>{stem + ".csv", stem + ".png"}));
  const std::string png = test::readFile(dir / "out" / (stem + ".png"));
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  if (const char* keep = std::getenv("TANDEM_KEEP_REPORT"))  // to look at it
    test::writeFile(std::filesystem::path(keep) / (stem + ".png"), png);
}

}  // namespace
}  // namespace tandem::store
