#include <filesystem>

#include <gtest/gtest.h>

#include "core/skeleton_text.hpp"
#include "run_command.hpp"
#include "synthetic_person.hpp"

namespace tandem {
namespace {

using test::runTandem;

double jsonNumber(const std::string& json, const std::string& key) {
  const auto k = json.find("\"" + key + "\":");
  EXPECT_NE(k, std::string::npos) << key << " in " << json;
  return k == std::string::npos ? -1 : std::stod(json.substr(k + key.size() + 3));
}

// The arm raise done wrong by a shorter person: the right elbow bent throughout.
std::vector<Skeleton> bentElbowArmRaise() {
  return test::perform(
      [](float t) {
        auto a = test::armRaise(t);
        a.rightElbow = 1.5f;
        return a;
      },
      120, 1.6f);
}

class ScoreCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratchDir("score");
    test::writeFile(dir_ + "/expert.csv", encodeTandemCsv(test::perform(test::armRaise, 150)));
    test::writeFile(dir_ + "/same.csv", encodeTandemCsv(test::perform(test::armRaise, 120, 1.6f)));
    test::writeFile(dir_ + "/wrong.csv", encodeTandemCsv(bentElbowArmRaise()));
  }
  std::string dir_;
};

TEST_F(ScoreCommand, JsonHasTheSessionCostFramesJointsAndLimbs) {
  const auto r =
      runTandem("score --expert " + dir_ + "/expert.csv --user " + dir_ + "/same.csv --json");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_LT(jsonNumber(r.out, "session_cost"), 0.05);
  EXPECT_EQ(jsonNumber(r.out, "frames"), 120);
  EXPECT_NE(r.out.find("\"joints\":{\"HipCenter\":0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"right forearm\":"), std::string::npos);
}

TEST_F(ScoreCommand, AWrongForearmCostsMoreAndShowsFirstInTheTable) {
  const auto good =
      runTandem("score --expert " + dir_ + "/expert.csv --user " + dir_ + "/same.csv --json");
  const auto bad =
      runTandem("score --expert " + dir_ + "/expert.csv --user " + dir_ + "/wrong.csv --json");
  ASSERT_EQ(bad.exitCode, 0) << bad.err;
  EXPECT_GT(jsonNumber(bad.out, "session_cost"), 5 * jsonNumber(good.out, "session_cost"));
  EXPECT_LT(jsonNumber(bad.out, "right forearm"), 0.6);
  const auto text =
      runTandem("score --expert " + dir_ + "/expert.csv --user " + dir_ + "/wrong.csv");
  ASSERT_EQ(text.exitCode, 0);
  const auto table = text.out.find("limb");
  ASSERT_NE(table, std::string::npos);
  // Worst first: the forearm or the hand beyond it (its direction follows the forearm's).
  const std::string firstRow = text.out.substr(text.out.find('\n', table) + 1, 13);
  EXPECT_TRUE(firstRow == "right forearm" || firstRow.starts_with("right hand")) << text.out;
}

TEST_F(ScoreCommand, WindowedGradingAgreesOnAWellPacedUser) {
  const auto full =
      runTandem("score --expert " + dir_ + "/expert.csv --user " + dir_ + "/same.csv --json");
  const auto band = runTandem("score --window 61 --expert " + dir_ + "/expert.csv --user " + dir_ +
                              "/same.csv --json");
  ASSERT_EQ(band.exitCode, 0) << band.err;
  EXPECT_NEAR(jsonNumber(band.out, "session_cost"), jsonNumber(full.out, "session_cost"), 1e-6);
}

TEST_F(ScoreCommand, BadInputNamesFileAndLineAndExitsWithTwo) {
  std::string text = encodeTandemCsv(test::perform(test::armRaise, 5));
  text.replace(text.find(",T,"), 3, ",X,");
  test::writeFile(dir_ + "/corrupt.csv", text);
  auto r = runTandem("score --expert " + dir_ + "/expert.csv --user " + dir_ + "/corrupt.csv");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find(dir_ + "/corrupt.csv: line 3: HipCenter: state must be T, I or N"),
            std::string::npos)
      << r.err;

  r = runTandem("score --expert " + dir_ + "/missing.csv --user " + dir_ + "/same.csv");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("missing.csv: No such file"), std::string::npos) << r.err;

  test::writeFile(dir_ + "/text.txt", "hello\n");
  r = runTandem("score --expert " + dir_ + "/text.txt --user " + dir_ + "/same.csv");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("text.txt: line 1: not a skeleton recording"), std::string::npos) << r.err;

  r = runTandem("score --expert " + dir_ + "/expert.csv");
  EXPECT_EQ(r.exitCode, 2);
  r = runTandem("score --expert " + dir_ + "/expert.csv --user " + dir_ + "/same.csv --window 0");
  EXPECT_EQ(r.exitCode, 2);
  r = runTandem("score --expert " + dir_ + "/expert.csv --user " + dir_ + "/same.csv --format xml");
  EXPECT_EQ(r.exitCode, 2);
}

TEST_F(ScoreCommand, PaperMethodIsSelectableAndNamed) {
  const auto paper = runTandem("score --method paper --expert " + dir_ + "/expert.csv --user " +
                               dir_ + "/wrong.csv --json");
  const auto product =
      runTandem("score --expert " + dir_ + "/expert.csv --user " + dir_ + "/wrong.csv --json");
  ASSERT_EQ(paper.exitCode, 0) << paper.err;
  EXPECT_NE(paper.out.find("\"method\":\"paper\""), std::string::npos) << paper.out;
  EXPECT_NE(product.out.find("\"method\":\"product\""), std::string::npos) << product.out;
  EXPECT_NE(jsonNumber(paper.out, "session_cost"), jsonNumber(product.out, "session_cost"));
  EXPECT_EQ(runTandem("score --method best --expert " + dir_ + "/expert.csv --user " + dir_ +
                      "/wrong.csv")
                .exitCode,
            2);
}

// --take: more takes of the expert; the user is graded against each, the session cost the mean
// over the takes, `take` the nearest. With the wrong elbow's recording as a second take, that
// performance costs the mean of what each take alone gives and is shown against the second take;
// the first take is still the nearest to a correct one.
TEST_F(ScoreCommand, MoreTakesCostTheMeanAndNameTheNearest) {
  const auto alone =
      runTandem("score --expert " + dir_ + "/expert.csv --user " + dir_ + "/wrong.csv --json");
  const auto itself =
      runTandem("score --expert " + dir_ + "/wrong.csv --user " + dir_ + "/wrong.csv --json");
  const auto two = runTandem("score --expert " + dir_ + "/expert.csv --take " + dir_ +
                             "/wrong.csv --user " + dir_ + "/wrong.csv --json");
  ASSERT_EQ(two.exitCode, 0) << two.err;
  EXPECT_EQ(jsonNumber(two.out, "take"), 2);
  const double mean =
      0.5 * (jsonNumber(alone.out, "session_cost") + jsonNumber(itself.out, "session_cost"));
  EXPECT_LT(jsonNumber(itself.out, "session_cost"), 0.1 * jsonNumber(alone.out, "session_cost"));
  EXPECT_NEAR(jsonNumber(two.out, "session_cost"), mean, 1e-4 * mean);
  const auto correct = runTandem("score --expert " + dir_ + "/expert.csv --take " + dir_ +
                                 "/wrong.csv --user " + dir_ + "/same.csv --json");
  EXPECT_EQ(jsonNumber(correct.out, "take"), 1);
  EXPECT_EQ(runTandem("score --expert " + dir_ + "/expert.csv --take " + dir_ +
                      "/nowhere.csv --user " + dir_ + "/same.csv")
                .exitCode,
            2);
}

// tandem eval grading --recordings: labelled recordings in correct/ and incorrect/, the first
// correct one the expert; the wrong elbow costs more than the other correct performer.
TEST_F(ScoreCommand, EvalGradingOnLabelledRecordings) {
  const std::string root = dir_ + "/labelled";
  std::filesystem::create_directories(root + "/correct");
  std::filesystem::create_directories(root + "/incorrect");
  test::writeFile(root + "/correct/a-expert.csv",
                  encodeTandemCsv(test::perform(test::armRaise, 150)));
  test::writeFile(root + "/correct/b.csv",
                  encodeTandemCsv(test::perform(test::armRaise, 120, 1.6f)));
  test::writeFile(root + "/incorrect/c.csv", encodeTandemCsv(bentElbowArmRaise()));
  const auto r = runTandem("eval grading --json --recordings " + root);
  EXPECT_EQ(r.exitCode, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("\"product\":{\"auc\":1,"), std::string::npos) << r.out;
  EXPECT_EQ(runTandem("eval grading --recordings " + dir_ + "/nowhere").exitCode, 2);
  EXPECT_EQ(runTandem("eval nothing").exitCode, 2);
}

// The band (--window) grades like the full width where the open end's best match lags in an
// expert's hold and then jumps ahead (idtw.hpp: the band lies mostly ahead of the best match).
// A band centred on the best match lost the horse stance's path at its holds: correct
// performers ended with red legs (Z 0.00-0.12) and the check failed.
TEST(EvalGradingCommand, TheBandPassesTheHorseStanceAsTheFullWidthDoes) {
  const auto r = runTandem("eval grading --exercise horse-stance --people 2 --window 121 --json");
  EXPECT_EQ(r.exitCode, 0) << r.err << r.out;
  const std::size_t product = r.out.find("\"product\":{");
  ASSERT_NE(product, std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"correct_all_good\":\"yes\"", product), std::string::npos) << r.out;
}

TEST(TrendCommand, JsonOfThePapersFeedbackSeries) {
  const auto r = runTandem(
      "trend --json 0.8043 0.6828 0.6454 0.6092 0.6618 0.5436 0.5662 0.4780 0.5222 0.4635");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(jsonNumber(r.out, "n"), 10);
  EXPECT_EQ(jsonNumber(r.out, "s"), -37);
  EXPECT_EQ(jsonNumber(r.out, "var_s"), 125);
  EXPECT_NEAR(jsonNumber(r.out, "p"), 0.0013, 5e-5);
  EXPECT_LT(jsonNumber(r.out, "sen_slope"), 0);
  EXPECT_NE(r.out.find("\"verdict\":\"improving\""), std::string::npos) << r.out;
}

TEST(TrendCommand, ReadsStandardInputAndRejectsGarbage) {
  auto r = runTandem("trend", "1.0\n1.2, 1.5\n1.9 2.4\n");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("getting worse"), std::string::npos) << r.out;
  r = runTandem("trend 1 2 three");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("'three' is not a number"), std::string::npos);
  r = runTandem("trend 1");
  EXPECT_EQ(r.exitCode, 2);
}

}  // namespace
}  // namespace tandem
