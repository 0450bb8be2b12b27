// The session database: schema and migrations, profiles, sessions read back equal and validated.

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "store/session_db.hpp"
#include "store/session_row.hpp"
#include "store_fixtures.hpp"

namespace tandem::store {
namespace {

std::string pragma(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, sql, -1, &st, nullptr);
  std::string out = sqlite3_step(st) == SQLITE_ROW
                        ? reinterpret_cast<const char*>(sqlite3_column_text(st, 0))
                        : "";
  sqlite3_finalize(st);
  sqlite3_close(db);
  return out;
}

TEST(SessionDb, NewDatabaseHasTheSchemaTheGuestAndWal) {
  const auto dir = test::scratchDir("schema");
  const std::string path = sessionDbPath(dir.string());
  auto db = SessionDb::open(path);
  ASSERT_TRUE(db) << db.error().message;
  EXPECT_EQ(db->schemaVersion(), kSchemaVersion);
  auto p = db->profiles();
  ASSERT_TRUE(p);
  ASSERT_EQ(p->size(), 1u);
  EXPECT_EQ((*p)[0].id, kGuestProfileId);
  EXPECT_EQ((*p)[0].name, "Guest");
  EXPECT_EQ(*db->integrityCheck(), "ok");
  EXPECT_EQ(pragma(path, "PRAGMA journal_mode;"), "wal");
  EXPECT_EQ(pragma(path, "PRAGMA user_version;"), std::to_string(kSchemaVersion));
}

TEST(SessionDb, TheWritingConnectionSyncsEveryCommit) {
  const auto dir = test::scratchDir("sync");
  auto db = SessionDb::open(sessionDbPath(dir.string()));
  ASSERT_TRUE(db);
  EXPECT_EQ(db->synchronousLevel(), 2);  // FULL: the WAL is fsynced at every commit
  ASSERT_TRUE(db->insertSession(test::sessionNumber(1)));
  auto again = SessionDb::open(sessionDbPath(dir.string()));
  ASSERT_TRUE(again);
  EXPECT_EQ(again->sessions()->size(), 1u);
}

TEST(SessionDb, ProfilesAddRenameAndRefuseBadNames) {
  const auto dir = test::scratchDir("profiles");
  auto db = SessionDb::open(sessionDbPath(dir.string()));
  ASSERT_TRUE(db);
  ASSERT_TRUE(db->addProfile("Maria"));
  ASSERT_TRUE(db->addProfile("Ahmed"));
  auto dup = db->addProfile("maria");
  ASSERT_FALSE(dup);
  EXPECT_EQ(dup.error().message, "a profile named \"maria\" exists");
  EXPECT_EQ(db->addProfile("").error().message, "a profile name cannot be empty");
  EXPECT_EQ(db->addProfile(" Bo").error().message,
            "a profile name cannot start or end with a space");
  EXPECT_EQ(db->addProfile("a\nb").error().message,
            "a profile name cannot hold control characters");
  EXPECT_EQ(db->addProfile(std::string(41, 'x')).error().message,
            "a profile name has at most 40 bytes");
  ASSERT_TRUE(db->renameProfile("Ahmed", "Ahmed K."));
  EXPECT_EQ(db->renameProfile("Nobody", "X").error().message, "no profile named \"Nobody\"");
  EXPECT_EQ(db->renameProfile("Guest", "X").error().message, "the guest profile keeps its name");
  EXPECT_EQ(db->renameProfile("Maria", "Ahmed K.").error().message,
            "a profile named \"Ahmed K.\" exists");
  auto p = db->profiles();
  ASSERT_TRUE(p);
  ASSERT_EQ(p->size(), 3u);
  EXPECT_EQ((*p)[0].name, "Guest");
  EXPECT_EQ((*p)[1].name, "Ahmed K.");
  EXPECT_EQ((*p)[2].name, "Maria");
}

TEST(SessionDb, SessionsReadBackEqualAndFiltered) {
  const auto dir = test::scratchDir("sessions");
  auto db = SessionDb::open(sessionDbPath(dir.string()));
  ASSERT_TRUE(db);
  auto maria = db->addProfile("Maria");
  ASSERT_TRUE(maria);
  for (std::uint64_t k = 0; k < 6; ++k) {
    ASSERT_TRUE(db->insertSession(
        test::sessionNumber(k, k % 2 ? maria->id : 1, k < 4 ? "arm-raise" : "squat")));
  }
  auto all = db->sessions();
  ASSERT_TRUE(all) << all.error().message;
  ASSERT_EQ(all->size(), 6u);
  auto mine = db->sessions(maria->id, "arm-raise");
  ASSERT_TRUE(mine);
  ASSERT_EQ(mine->size(), 2u);
  EXPECT_EQ((*mine)[0].record, test::sessionNumber(1, maria->id));
  EXPECT_EQ((*mine)[1].record, test::sessionNumber(3, maria->id));
  EXPECT_LT((*mine)[0].record.startUnixMs, (*mine)[1].record.startUnixMs);
}

TEST(SessionDb, ARowEditedToNonsenseIsAnErrorNamingRowAndColumn) {
  const auto dir = test::scratchDir("badrow");
  const std::string path = sessionDbPath(dir.string());
  {
    auto db = SessionDb::open(path);
    ASSERT_TRUE(db);
    ASSERT_TRUE(db->insertSession(test::sessionNumber(1)));
  }
  test::runSql(path, "UPDATE sessions SET limb_scores = x'0000c07f' WHERE id = 1;");
  auto db = SessionDb::open(path);
  ASSERT_TRUE(db);
  auto s = db->sessions();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, "session row 1: limb_scores holds 4 bytes, not 76");
  test::runSql(path,
               "UPDATE sessions SET limb_scores = zeroblob(76), session_cost = -1 WHERE id = 1;");
  EXPECT_EQ(db->sessions().error().message,
            "session row 1: session_cost is not a finite cost >= 0");
}

TEST(SessionDb, ADatabaseFromANewerFirmwareIsRefusedAndLeftAlone) {
  const auto dir = test::scratchDir("newer");
  const std::string path = sessionDbPath(dir.string());
  ASSERT_TRUE(SessionDb::open(path));
  test::runSql(path, "PRAGMA user_version = 99;");
  auto db = SessionDb::open(path);
  ASSERT_FALSE(db);
  EXPECT_NE(db.error().message.find("schema version 99 is newer than this firmware's " +
                                    std::to_string(kSchemaVersion)),
            std::string::npos)
      << db.error().message;
  EXPECT_EQ(pragma(path, "PRAGMA user_version;"), "99");
}

TEST(SessionDb, AnOldSchemaIsMigratedInPlace) {
  const auto dir = test::scratchDir("migrate");
  const std::string path = sessionDbPath(dir.string());
  test::runSql(path, "CREATE TABLE unrelated(x);");  // a version-0 database: only user_version = 0
  auto db = SessionDb::open(path);
  ASSERT_TRUE(db) << db.error().message;
  EXPECT_EQ(db->schemaVersion(), kSchemaVersion);
  EXPECT_EQ(db->profiles()->size(), 1u);
  auto ro = SessionDb::open(path, SessionDb::Mode::ReadOnly);
  ASSERT_TRUE(ro);
}

TEST(SessionRow, DecoderChecksEveryField) {
  const SessionRecord good = test::sessionNumber(5);
  const auto joints = encodeFloats(good.jointCosts);
  const auto limbs = encodeFloats(good.limbScores);
  SessionRow row{7,
                 1,
                 good.routine(),
                 good.hash(),
                 good.startUnixMs,
                 1,
                 good.durationS,
                 good.sessionCost,
                 joints,
                 limbs,
                 std::nullopt,
                 std::nullopt,
                 {},
                 {},
                 0,
                 {},
                 std::nullopt};  // stored before repetitions and scores were kept
  auto ok = decodeSessionRow(row);
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->sessionCost, good.sessionCost);
  auto with = [&](auto change) {
    SessionRow r = row;
    change(r);
    auto d = decodeSessionRow(r);
    return d ? std::string("accepted") : d.error().message;
  };
  EXPECT_EQ(with([](SessionRow& r) { r.profileId = 0; }),
            "session row 7: profile is not a profile id");
  EXPECT_EQ(with([](SessionRow& r) { r.routineId = ""; }),
            "session row 7: routine is empty, too long or not printable");
  EXPECT_EQ(with([](SessionRow& r) { r.startUnixMs = -5; }),
            "session row 7: start_ms is not a time between 1970 and 2200");
  EXPECT_EQ(with([](SessionRow& r) { r.feedback = 2; }),
            "session row 7: feedback is neither 0 nor 1");
  EXPECT_EQ(with([](SessionRow& r) { r.durationS = 1e9; }),
            "session row 7: duration_s is not a duration within a day");
  EXPECT_EQ(with([](SessionRow& r) { r.sessionCost = std::numeric_limits<double>::quiet_NaN(); }),
            "session row 7: session_cost is not a finite cost >= 0");
}

}  // namespace
}  // namespace tandem::store
