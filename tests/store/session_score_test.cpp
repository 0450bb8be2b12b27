// The 0-100 score in the store (SPEC §8): kept as the result showed it (it is measured above the
// floor of the session's source, which the stored cost alone does not hold), the schema 3 -> 4
// migration keeps an old database's sessions with their score unknown, and the profile report
// gives the stored score where it is known and maps the cost only where it is not.

#include <gtest/gtest.h>

#include "core/coaching/session_score.hpp"
#include "store/profile_report.hpp"
#include "store/session_db.hpp"
#include "store/session_row.hpp"
#include "store_fixtures.hpp"

namespace tandem::store {
namespace {

// A database as firmware with schema 3 left it: a profile and one session (no repetitions).
void writeSchemaThreeDatabase(const std::string& path) {
  test::runSql(
      path,
      "CREATE TABLE profiles(id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE COLLATE "
      "NOCASE, created_ms INTEGER NOT NULL);"
      "INSERT INTO profiles(id, name, created_ms) VALUES(1, 'Guest', 0);"
      "INSERT INTO profiles(id, name, created_ms) VALUES(2, 'Ana', 5);"
      "CREATE TABLE sessions(id INTEGER PRIMARY KEY, profile_id INTEGER NOT NULL REFERENCES "
      "profiles(id), routine_id TEXT NOT NULL, routine_hash TEXT NOT NULL, start_ms INTEGER "
      "NOT NULL, feedback INTEGER NOT NULL, duration_s REAL NOT NULL, session_cost REAL NOT "
      "NULL, joint_costs BLOB NOT NULL, limb_scores BLOB NOT NULL, reps INTEGER, reps_target "
      "INTEGER, rom_reached BLOB, rom_target BLOB, rom_main INTEGER, rom_per_repetition "
      "BLOB);"
      "CREATE INDEX sessions_by_profile_routine ON sessions(profile_id, routine_id, "
      "start_ms);"
      "INSERT INTO sessions(id, profile_id, routine_id, routine_hash, start_ms, feedback, "
      "duration_s, session_cost, joint_costs, limb_scores) VALUES(1, 2, 'bar-curl', 'h', "
      "1765000000000, 1, 30.0, 4.5, zeroblob(80), zeroblob(76));"
      "PRAGMA user_version = 3;");
}

TEST(StoredScore, ASchemaThreeDatabaseKeepsItsSessionsWithTheirScoreUnknown) {
  const auto dir = test::scratchDir("score-migrate-3");
  const std::string path = sessionDbPath(dir.string());
  writeSchemaThreeDatabase(path);
  {  // `tandem export` before the kiosk upgraded it: read as it is
    auto ro = SessionDb::open(path, SessionDb::Mode::ReadOnly);
    ASSERT_TRUE(ro) << ro.error().message;
    EXPECT_EQ(ro->schemaVersion(), 3);
    auto s = ro->sessions();
    ASSERT_TRUE(s) << s.error().message;
    ASSERT_EQ(s->size(), 1u);
    EXPECT_EQ(s->front().record.score, kScoreUnknown);
  }
  auto db = SessionDb::open(path);
  ASSERT_TRUE(db) << db.error().message;
  EXPECT_EQ(db->schemaVersion(), 4);
  auto old = db->sessions();
  ASSERT_TRUE(old) << old.error().message;
  ASSERT_EQ(old->size(), 1u);
  EXPECT_FLOAT_EQ(old->front().record.sessionCost, 4.5f);
  EXPECT_EQ(old->front().record.score, kScoreUnknown) << "stored before scores were kept";

  SessionRecord fresh = test::sessionNumber(3, 2, "bar-curl");
  fresh.score = 87;
  ASSERT_TRUE(db->insertSession(fresh));
  auto all = db->sessions(2);
  ASSERT_TRUE(all) << all.error().message;
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ(all->back().record, fresh);
  EXPECT_EQ(all->back().record.score, 87);
}

TEST(StoredScore, TheReportGivesTheStoredScoreAndMapsTheCostOnlyWhereNoneWasKept) {
  const auto dir = test::scratchDir("score-report");
  auto db = SessionDb::open(sessionDbPath(dir.string()));
  ASSERT_TRUE(db) << db.error().message;
  const Profile ana = *db->addProfile("Ana");
  constexpr float kStillCost = 12.0f;
  SessionRecord before = test::sessionNumber(0, ana.id, "bar-curl");
  before.sessionCost = 9.0f;  // stored before scores were kept
  SessionRecord shown = test::sessionNumber(1, ana.id, "bar-curl");
  shown.sessionCost = 9.0f;  // a session through the tracker, shown above its floor
  shown.score = 93;
  ASSERT_NE(coaching::sessionScore(shown.sessionCost, kStillCost), 93)
      << "the cost alone must map to another score for this to tell the two apart";
  ASSERT_TRUE(db->insertSession(before));
  ASSERT_TRUE(db->insertSession(shown));
  const RoutineBook book{{"bar-curl", {"Bar curl", kStillCost}}};
  auto report = profileReport(*db, ana, book);
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_EQ(report->sessions.size(), 2u);
  EXPECT_EQ(report->sessions[0].score, coaching::sessionScore(9.0f, kStillCost));
  EXPECT_EQ(report->sessions[1].score, 93) << "the score the result showed";
}

TEST(StoredScore, TheDecoderRefusesAScoreOutsideZeroToHundred) {
  const SessionRecord good = test::sessionNumber(5);
  test::SessionRowBlobs blobs;
  SessionRow row = test::schemaOneRow(good, blobs);
  row.score = 100;
  ASSERT_TRUE(decodeSessionRow(row));
  EXPECT_EQ(decodeSessionRow(row)->score, 100);
  row.score = 101;
  EXPECT_EQ(decodeSessionRow(row).error().message,
            "session row 7: score is not a score from 0 to 100");
  row.score = -1;
  EXPECT_FALSE(decodeSessionRow(row));
  row.score.reset();
  EXPECT_EQ(decodeSessionRow(row)->score, kScoreUnknown);
}

}  // namespace
}  // namespace tandem::store
