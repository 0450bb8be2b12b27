// The evaluation's arithmetic (firmware/src/eval): AUC and Spearman's rho on small made-up
// samples whose values are known by hand, and the real sets' layout and subject split on a
// made-up folder (no shared data needed).

#include <cmath>
#include <filesystem>
#include <fstream>
#include <vector>

#include <gtest/gtest.h>

#include "eval/rank_stats.hpp"
#include "eval/real_grading.hpp"
#include "eval/real_sets.hpp"

namespace tandem::eval {
namespace {

TEST(GradingEvalStats, AucCountsMistakenOverCorrectPairsWithTiesHalf) {
  const std::vector<float> correct = {1, 2, 3}, mistaken = {2, 4};
  // Pairs (m, c): (2,1) win, (2,2) tie, (2,3) loss, (4, *) three wins: (1 + 0.5 + 3) / 6.
  EXPECT_FLOAT_EQ(areaUnderCurve(correct, mistaken), 4.5f / 6.0f);
  EXPECT_FLOAT_EQ(areaUnderCurve(std::vector<float>{1, 2}, std::vector<float>{3, 4}), 1.0f);
  EXPECT_FLOAT_EQ(areaUnderCurve(std::vector<float>{3, 4}, std::vector<float>{1, 2}), 0.0f);
  EXPECT_TRUE(std::isnan(areaUnderCurve({}, mistaken)));
}

TEST(GradingEvalStats, SpearmanOfMonotoneAndReversedSamples) {
  const std::vector<float> x = {0.1f, 0.5f, 0.2f, 9.0f}, y = {1, 3, 2, 4};
  EXPECT_FLOAT_EQ(spearman(x, y), 1.0f);  // the same order, whatever the spacing
  const std::vector<float> reversed = {4, 2, 3, 1};
  EXPECT_FLOAT_EQ(spearman(x, reversed), -1.0f);
  EXPECT_TRUE(std::isnan(spearman(x, std::vector<float>{2, 2, 2, 2})));  // no spread
  EXPECT_TRUE(std::isnan(spearman(std::vector<float>{1}, std::vector<float>{1})));
}

TEST(GradingEvalStats, SpearmanGivesTiedValuesTheirMeanRank) {
  // x ranks 1, 2.5, 2.5, 4; y ranks 1, 2, 3, 4. Pearson of the ranks: centred x (-1.5, 0, 0,
  // 1.5), y (-1.5, -0.5, 0.5, 1.5): sxy = 4.5, sxx = 4.5, syy = 5, rho = 4.5 / sqrt(22.5).
  const std::vector<float> x = {1, 2, 2, 3}, y = {10, 20, 30, 40};
  EXPECT_NEAR(spearman(x, y), 4.5 / std::sqrt(22.5), 1e-6);
  // Textbook example with ties in both (n = 5): x (1, 2, 2, 4, 5) ranks 1, 2.5, 2.5, 4, 5;
  // y (2, 1, 3, 3, 5) ranks 2, 1, 3.5, 3.5, 5; centred: x (-2, -.5, -.5, 1, 2),
  // y (-1, -2, .5, .5, 2): sxy = 2 + 1 - .25 + .5 + 4 = 7.25, sxx = 9.5, syy = 9.5.
  EXPECT_NEAR(spearman(std::vector<float>{1, 2, 2, 4, 5}, std::vector<float>{2, 1, 3, 3, 5}),
              7.25 / 9.5, 1e-6);
}

class RealSetsLayout : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("tandem-real-sets-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    std::filesystem::remove_all(root_);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  void touch(const std::filesystem::path& p, const std::string& text = "") {
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  std::filesystem::path root_;
};

TEST_F(RealSetsLayout, FindsGroupsExpertsAndSubjects) {
  for (const char* f : {"correct/m01_s01_e01.txt", "correct/m01_s01_e02.txt",
                        "incorrect/m01_s01_e01.txt", "correct/m01_s02_e01.txt",
                        "incorrect/m01_s02_e01.txt"})
    touch(root_ / "ui-prmd/m01" / f);
  // IntelliRehabDS: gesture 4 has both labels (the expert its first correct repetition by name,
  // 10 before 5); gesture 0 only correct ones.
  for (const char* f : {"215_18_4_10_1_stand.txt", "215_18_4_5_1_stand.txt",
                        "215_18_4_1_2_stand.txt", "215_18_0_1_1_stand.txt",
                        "215_18_0_2_1_stand.txt"})
    touch(root_ / "irds" / f);
  touch(root_ / "kimore/Es1/E_ID1.csv");
  touch(root_ / "kimore/Es1/E_ID3.csv");
  touch(root_ / "kimore/Es1/P_ID5.csv");
  touch(root_ / "kimore/scores.tsv",
        "file\tgroup\tsubject\texercise\tTS\tPO\tCF\n"
        "Es1/E_ID1.csv\tExpert\tE_ID1\t1\t48\t14\t34\n"
        "Es1/E_ID3.csv\tExpert\tE_ID3\t1\t40\t12\t28\n"
        "Es1/P_ID5.csv\tParkinson\tP_ID5\t1\t20.5\t5\t15.5\n"
        "Es1/P_ID7.csv\tParkinson\tP_ID7\t1\t20\t5\t15\n");  // no file: left out
  auto groups = findRealSets(root_);
  ASSERT_TRUE(groups) << groups.error().message;
  ASSERT_EQ(groups->size(), 4u);
  const RealGroup& s2 = (*groups)[1];
  EXPECT_EQ(s2.set, RealSet::UiPrmd);
  EXPECT_EQ(s2.expert.path.filename(), "m01_s02_e01.txt");
  EXPECT_EQ(s2.expert.ordinal, 2u);
  ASSERT_EQ(s2.takes.size(), 1u);
  EXPECT_TRUE(s2.takes[0].mistaken);
  const RealGroup& irds = (*groups)[2];
  EXPECT_EQ(irds.exercise, "gesture 4");
  EXPECT_EQ(irds.expert.path.filename(), "215_18_4_10_1_stand.txt");
  EXPECT_EQ(irds.takes.size(), 2u);
  const RealGroup& kimore = (*groups)[3];
  EXPECT_EQ(kimore.expert.subject, "E_ID1");
  ASSERT_EQ(kimore.takes.size(), 2u);
  EXPECT_FLOAT_EQ(kimore.takes[1].scores.total, 20.5f);
  EXPECT_FLOAT_EQ(kimore.takes[1].scores.goal, 15.5f);

  // Every other subject of each set (within KIMORE's clinical groups): E_ID3 is the second
  // expert, P_ID5 the first Parkinson's.
  auto odd = parseSubjectSplit("odd");
  auto even = parseSubjectSplit("even");
  auto named = parseSubjectSplit("s02,P_ID5");
  ASSERT_TRUE(odd && even && named);
  EXPECT_FALSE(odd->keeps(s2.takes[0]));
  EXPECT_TRUE(even->keeps(s2.takes[0]));
  EXPECT_TRUE(named->keeps(s2.takes[0]));
  EXPECT_TRUE(even->keeps(kimore.takes[0]));
  EXPECT_TRUE(odd->keeps(kimore.takes[1]));
  EXPECT_TRUE(named->keeps(kimore.takes[1]));
  EXPECT_FALSE(parseSubjectSplit("s01,,s02"));
  EXPECT_FALSE(findRealSets(root_ / "nowhere"));

  // Routines of two takes: the first two correct repetitions (s02 has one: left out), the first
  // two experts.
  auto two = findRealSets(root_, 2);
  ASSERT_TRUE(two) << two.error().message;
  ASSERT_EQ(two->size(), 3u);
  EXPECT_EQ((*two)[0].expert.path.filename(), "m01_s01_e01.txt");
  ASSERT_EQ((*two)[0].moreExpertTakes.size(), 1u);
  EXPECT_EQ((*two)[0].moreExpertTakes[0].path.filename(), "m01_s01_e02.txt");
  ASSERT_EQ((*two)[0].takes.size(), 1u);
  EXPECT_TRUE((*two)[0].takes[0].mistaken);
  EXPECT_EQ((*two)[1].moreExpertTakes[0].path.filename(), "215_18_4_5_1_stand.txt");
  EXPECT_EQ((*two)[2].moreExpertTakes[0].subject, "E_ID3");
  ASSERT_EQ((*two)[2].takes.size(), 1u);
  EXPECT_EQ((*two)[2].takes[0].subject, "P_ID5");
}

TEST(GradingEvalStats, ScoresCountCorrectTakesExcellentAndMistakenOnesBelowGood) {
  RealGroup group;
  group.exercise = "m01";
  group.takes.resize(4);
  group.takes[2].mistaken = group.takes[3].mistaken = true;
  GradedGroup graded;
  graded.group = &group;
  // (score, C_still alone's score, above the takes' floor) per take: correct 90 / 70 / 95 and
  // 84 / 86 / 88; mistaken 59 / 20 / 61 and 60 / 50 / 70.
  const int scores[4][3] = {{90, 70, 95}, {84, 86, 88}, {59, 20, 61}, {60, 50, 70}};
  for (std::size_t k = 0; k < 4; ++k) {
    GradedTake t;
    t.take = &group.takes[k];
    t.productCost = float(k);
    t.score = scores[k][0];
    t.stillScore = scores[k][1];
    t.floorScore = scores[k][2];
    graded.takes.push_back(t);
  }
  const auto figures = realFigures({graded});
  ASSERT_EQ(figures.size(), 2u);  // the movement and its pooled row
  for (const ExerciseFigures& f : figures) {
    EXPECT_EQ(f.scores.correct, 2u);
    EXPECT_EQ(f.scores.mistaken, 2u);
    EXPECT_EQ(f.scores.correctExcellent, 1u);
    EXPECT_EQ(f.scores.mistakenBelowGood, 1u);
    EXPECT_EQ(f.scores.stillCorrectExcellent, 1u);
    EXPECT_EQ(f.scores.stillMistakenBelowGood, 2u);
    EXPECT_EQ(f.scores.floorCorrectExcellent, 2u);
    EXPECT_EQ(f.scores.floorMistakenBelowGood, 0u);
  }
}

}  // namespace
}  // namespace tandem::eval
