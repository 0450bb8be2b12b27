// tandem eval reps --keep: the voted skeletons of each virtual performance are kept, and a later
// run reads them back instead of rendering (and, from depth, tracking) them again, counting and
// ranging as the run that kept them.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "eval/reps_eval.hpp"

namespace tandem::eval {
namespace {

namespace fs = std::filesystem;

TEST(EvalRepsKeep, AKeptRunIsReadBackAndCountsAndRangesAsTheRunThatKeptIt) {
  const fs::path dir = fs::temp_directory_path() / "tandem-eval-reps-keep";
  fs::remove_all(dir);
  auto kept = evaluateVirtualRepetitions(2, false, "bar-curl", dir.string());
  ASSERT_TRUE(kept.has_value()) << kept.error().message;
  ASSERT_EQ(kept->size(), 1u);
  // The expert and two people, each correct and mistaken.
  std::size_t files = 0;
  for (const auto& f : fs::directory_iterator(dir)) files += f.path().extension() == ".csv";
  EXPECT_EQ(files, 5u);

  auto again = evaluateVirtualRepetitions(2, false, "bar-curl", dir.string());
  ASSERT_TRUE(again.has_value()) << again.error().message;
  const VirtualRepGroup &a = kept->front(), &b = again->front();
  ASSERT_EQ(a.checks.size(), b.checks.size());
  for (std::size_t k = 0; k < a.checks.size(); ++k) {
    EXPECT_EQ(a.checks[k].counted, b.checks[k].counted) << a.checks[k].who;
    for (std::size_t angle = 0; angle < kMotionAngleCount; ++angle) {
      if (!a.worked[angle] || std::isnan(a.checks[k].worstError[angle])) continue;
      EXPECT_NEAR(a.checks[k].worstError[angle], b.checks[k].worstError[angle], 0.2)  // 10 um
          << a.checks[k].who << " " << motionAngleName(angle);
    }
  }

  // Read back, not made again: a kept performance replaced by another's is refused.
  fs::copy_file(dir / "bar-curl-skeletons-expert.csv",
                dir / "bar-curl-skeletons-person2-of2-mistaken.csv",
                fs::copy_options::overwrite_existing);
  EXPECT_FALSE(evaluateVirtualRepetitions(2, false, "bar-curl", dir.string()).has_value());
  fs::remove_all(dir);
}

// From depth only the user is tracked: the expert's recording is a routine's, recorded as
// skeletons, so the counter's model, the worked angles and their targets are the skeleton run's.
// The people's kept skeletons stand in for their tracked ones here (read back, not tracked).
TEST(EvalRepsKeep, FromDepthTheExpertIsTheRoutinesSkeletonRecording) {
  const fs::path dir = fs::temp_directory_path() / "tandem-eval-reps-depth-expert";
  fs::remove_all(dir);
  auto skeletons = evaluateVirtualRepetitions(1, false, "bar-curl", dir.string());
  ASSERT_TRUE(skeletons.has_value()) << skeletons.error().message;
  for (const char* who : {"person2-of1-correct", "person2-of1-mistaken"})
    fs::copy_file(dir / (std::string("bar-curl-skeletons-") + who + ".csv"),
                  dir / (std::string("bar-curl-depth-") + who + ".csv"));

  auto depth = evaluateVirtualRepetitions(1, true, "bar-curl", dir.string());
  ASSERT_TRUE(depth.has_value()) << depth.error().message;
  EXPECT_FALSE(fs::exists(dir / "bar-curl-depth-expert.csv"));
  const VirtualRepGroup &s = skeletons->front(), &d = depth->front();
  EXPECT_EQ(d.expertRepetitions, s.expertRepetitions);
  for (std::size_t angle = 0; angle < kMotionAngleCount; ++angle) {
    EXPECT_EQ(d.worked[angle], s.worked[angle]) << motionAngleName(angle);
    if (s.worked[angle]) {
      EXPECT_NEAR(d.target[angle], s.target[angle], 0.05)  // read back from the kept file
          << motionAngleName(angle);
    }
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tandem::eval
