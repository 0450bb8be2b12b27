// The idle screen's roster kept current off the frame loop: loaded at start, reloaded when another
// connection changed the profiles, the last pick kept in the state folder (and a damaged pick
// file read as the guest).

#include <gtest/gtest.h>

#include <fstream>

#include "store/roster_watch.hpp"
#include "store_fixtures.hpp"

namespace tandem::store {
namespace {

std::vector<std::string> names(const RosterSnapshot& s) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < s.count; ++i) out.emplace_back(s.profiles[i].view());
  return out;
}

TEST(RosterWatch, LoadsAtStartAndAgainWhenTheProfilesChange) {
  const auto dir = test::scratchDir("roster");
  const std::string path = sessionDbPath(dir.string());
  auto db = SessionDb::open(path);
  ASSERT_TRUE(db);
  ASSERT_TRUE(db->addProfile("Ben"));
  auto watch = RosterWatch::start(path, dir.string(), 20);
  ASSERT_TRUE(watch) << watch.error().message;
  RosterSnapshot snap;
  ASSERT_TRUE((*watch)->latest(snap, 0));
  EXPECT_EQ(names(snap), (std::vector<std::string>{"Guest", "Ben"}));
  EXPECT_FALSE((*watch)->latest(snap, snap.version)) << "nothing new";

  ASSERT_TRUE(db->addProfile("Ana"));
  ASSERT_TRUE(db->renameProfile("Ben", "Benjamin"));
  (*watch)->reloadNow();
  ASSERT_TRUE((*watch)->latest(snap, snap.version));
  EXPECT_EQ(names(snap), (std::vector<std::string>{"Guest", "Ana", "Benjamin"}));
  EXPECT_EQ(snap.profiles[snap.indexOf(snap.profiles[2].id)].view(), "Benjamin");
  EXPECT_EQ(snap.indexOf(999), 0u) << "an unknown id is the guest";

  // Without being asked: within the poll interval (20 ms here; the kiosk uses a second).
  const std::uint64_t v = snap.version;
  ASSERT_TRUE(db->addProfile("Cy"));
  for (int i = 0; i < 500 && (*watch)->version() == v; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE((*watch)->latest(snap, v));
  EXPECT_EQ(snap.count, 4u);
}

TEST(RosterWatch, KeepsTheLastPickAndReadsADamagedOneAsTheGuest) {
  const auto dir = test::scratchDir("roster-pick");
  const std::string path = sessionDbPath(dir.string());
  std::int64_t ana = 0;
  {
    auto db = SessionDb::open(path);
    ASSERT_TRUE(db);
    ana = db->addProfile("Ana")->id;
  }
  EXPECT_EQ(readLastProfile(dir.string()), kGuestProfileId) << "no file yet";
  {
    auto watch = RosterWatch::start(path, dir.string());
    ASSERT_TRUE(watch);
    (*watch)->remember(ana);
    (*watch)->reloadNow();  // the pick is written by the watcher's thread
  }
  EXPECT_EQ(readLastProfile(dir.string()), ana);
  auto again = RosterWatch::start(path, dir.string());
  ASSERT_TRUE(again);
  RosterSnapshot snap;
  ASSERT_TRUE((*again)->latest(snap, 0));
  EXPECT_EQ(snap.lastPicked, ana);
  again->reset();
  for (const char* bad : {"", "x12\n", "-4\n", "12 13\n", "99999999999999999999999\n"}) {
    std::ofstream(dir / std::string(kLastProfileFile), std::ios::trunc) << bad;
    EXPECT_EQ(readLastProfile(dir.string()), kGuestProfileId) << "'" << bad << "'";
  }
  EXPECT_EQ(readLastProfile(""), kGuestProfileId);
}

TEST(RosterWatch, NeedsTheDatabaseToExist) {
  const auto dir = test::scratchDir("roster-none");
  auto watch = RosterWatch::start(sessionDbPath(dir.string()), dir.string());
  EXPECT_FALSE(watch);
}

}  // namespace
}  // namespace tandem::store
