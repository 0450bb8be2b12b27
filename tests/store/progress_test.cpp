// Progress on the result screen from the stored history (SPEC §8).

#include <gtest/gtest.h>

#include "store/progress.hpp"
#include "store_fixtures.hpp"

namespace tandem::store {
namespace {

TEST(Progress, FiveSessionsAreTheFewestThatCanShowATrendAtFivePercent) {
  // n = 4: S = -6, Var = 8.67, z = 1.70, p = 0.09; n = 5: S = -10, Var = 16.7, z = 2.20, p = 0.028.
  EXPECT_EQ(fewestSessionsForVerdict(0.05), 5u);
}

TEST(Progress, FallingCostsReadImprovingWithTheirSenLine) {
  const std::vector<double> costs = {9, 8, 7, 6, 5};
  const Progress p = progressOf(costs);
  EXPECT_EQ(p.verdict, TrendVerdict::Improving);
  EXPECT_FLOAT_EQ(p.slope, -1.0f);
  EXPECT_FLOAT_EQ(p.intercept, 9.0f);
  EXPECT_EQ(p.costHistory, (std::vector<float>{9, 8, 7, 6, 5}));
}

TEST(Progress, RisingCostsReadGettingWorseAndNoiseReadsNoClearTrend) {
  EXPECT_EQ(progressOf(std::vector<double>{1, 2, 3, 4, 5, 6}).verdict,
            TrendVerdict::GettingWorse);
  EXPECT_EQ(progressOf(std::vector<double>{5, 3, 6, 2, 5, 4, 3, 5}).verdict,
            TrendVerdict::NoClearTrend);
}

TEST(Progress, TooFewSessionsReadNotEnoughData) {
  EXPECT_EQ(progressOf(std::vector<double>{4, 3, 2, 1}).verdict,
            TrendVerdict::NotEnoughData);
  EXPECT_EQ(progressOf(std::vector<double>{}).verdict, TrendVerdict::NotEnoughData);
}

TEST(Progress, OnlyTheLatestSessionsCount) {
  std::vector<double> costs(40, 0.0);
  for (std::size_t i = 0; i < 40; ++i) costs[i] = i < 10 ? 100.0 : 50.0 - static_cast<double>(i);
  const Progress p = progressOf(costs);
  EXPECT_EQ(p.costHistory.size(), kTrendHistoryMax);
  EXPECT_FLOAT_EQ(p.costHistory.front(), 40.0f);
  EXPECT_EQ(p.verdict, TrendVerdict::Improving);
}

TEST(Progress, FromTheDatabasePerProfileAndRoutine) {
  const auto dir = test::scratchDir("progress");
  auto db = SessionDb::open(sessionDbPath(dir.string()));
  ASSERT_TRUE(db);
  auto ana = db->addProfile("Ana");
  ASSERT_TRUE(ana);
  for (int k = 0; k < 6; ++k) {
    SessionRecord mine = test::sessionNumber(static_cast<std::uint64_t>(k), ana->id);
    mine.sessionCost = 10.0f - static_cast<float>(k);
    ASSERT_TRUE(db->insertSession(mine));
    SessionRecord guest = test::sessionNumber(static_cast<std::uint64_t>(k), 1);
    guest.sessionCost = static_cast<float>(k);  // someone else getting worse: not Ana's trend
    ASSERT_TRUE(db->insertSession(guest));
  }
  auto p = progressFor(*db, ana->id, "arm-raise");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->verdict, TrendVerdict::Improving);
  EXPECT_EQ(p->costHistory.size(), 6u);
  auto g = progressFor(*db, 1, "arm-raise");
  ASSERT_TRUE(g);
  EXPECT_EQ(g->verdict, TrendVerdict::GettingWorse);
  auto none = progressFor(*db, ana->id, "squat");
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->costHistory.empty());
}

}  // namespace
}  // namespace tandem::store
