// The loop's grading stage measures each session's noise floor on the countdown's frames (SPEC
// §7.1: what sensor noise does to each limb, measured on this user standing still), per feature
// on the stillest of their seconds, and falls back to the typical noise without them.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "loop/grading_stage.hpp"
#include "synthetic_person.hpp"

namespace tandem::loop {
namespace {

constexpr std::size_t kForearmL = index(Joint::WristLeft);
constexpr std::size_t kShinR = index(Joint::AnkleRight);

Routine armRaiseRoutine() {
  Routine r;
  r.id = "arm-raise";
  r.name = "Arm raise";
  r.frames = test::perform(test::armRaise, 150);
  return r;
}

// A person standing in the start pose with isotropic jitter of sigmaM per axis and joint.
std::vector<Skeleton> standing(std::size_t frames, float sigmaM, unsigned seed) {
  const Skeleton pose = test::posePerson(test::armRaise(0.0f), 1.70f, Vec3::Zero());
  std::mt19937 rng(seed);
  std::normal_distribution<float> n(0, sigmaM);
  std::vector<Skeleton> out(frames, pose);
  for (Skeleton& s : out) {
    for (auto& p : s.position) p += Vec3(n(rng), n(rng), n(rng));
  }
  return out;
}

TEST(GradingStage, TheCountdownsStillFramesSetTheNoiseFloorOfTheNextSession) {
  const std::vector<Routine> routines{armRaiseRoutine()};
  GradingStage stage;
  ASSERT_TRUE(stage.configure(routines, 0));
  const FeatureNoise typical = typicalFeatureNoise();

  // 12 mm of jitter: three times the typical 4 mm, so every measured sigma is well above the
  // typical one (the measurement is kept within 4x of it).
  for (const Skeleton& s : standing(GradingStage::kStillFrames, 0.012f, 1)) stage.observeStill(s);
  stage.reset();
  const FeatureNoise noisy = stage.userNoise();
  for (std::size_t i = 1; i < kJointCount; ++i) {
    EXPECT_GT(noisy.length[i], 0.0f) << jointName(i) << ": not measured";
    EXPECT_GT(noisy.sigma[i], 1.5f * typical.sigma[i]) << jointName(i);
  }

  // The next session measures its own countdown: 2 mm of jitter lies below the typical noise.
  for (const Skeleton& s : standing(GradingStage::kStillFrames, 0.002f, 2)) stage.observeStill(s);
  stage.reset();
  EXPECT_LT(stage.userNoise().sigma[kForearmL], typical.sigma[kForearmL]);
  EXPECT_LT(stage.userNoise().sigma[kShinR], typical.sigma[kShinR]);

  // A session without countdown frames (none observed since the last reset) grades with the
  // typical noise, not the previous user's.
  stage.reset();
  EXPECT_EQ(stage.userNoise().sigma, typical.sigma);
}

// The person shifts during the countdown's first second and stands still for the other two: the
// noise floor is that of the still part, not inflated by the shift.
TEST(GradingStage, MotionInPartOfTheCountdownDoesNotInflateTheNoiseFloor) {
  const std::vector<Routine> routines{armRaiseRoutine()};
  GradingStage stage;
  ASSERT_TRUE(stage.configure(routines, 0));
  std::vector<Skeleton> frames = standing(GradingStage::kStillFrames, 0.004f, 3);
  for (std::size_t k = 0; k < 30; ++k) {
    // The left arm swings out and back (0.6 rad at the shoulder) in the first second.
    const float a = 0.6f * std::sin(3.14159265f * float(k) / 30.0f);
    Skeleton& s = frames[k];
    const Vec3 shoulder = s[index(Joint::ShoulderLeft)];
    const Eigen::AngleAxisf r(a, Vec3::UnitZ());
    for (Joint j : {Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft})
      s.position[index(j)] = shoulder + r * (s[index(j)] - shoulder);
  }
  const FeatureNoise still = measureFeatureNoise(std::span<const Skeleton>(frames).subspan(30, 30));
  for (const Skeleton& s : frames) stage.observeStill(s);
  stage.reset();
  EXPECT_LE(stage.userNoise().sigma[kForearmL], still.sigma[kForearmL] * 1.0001f);
  EXPECT_LT(stage.userNoise().sigma[kForearmL], 1.5f * typicalFeatureNoise().sigma[kForearmL]);
}

// A routine of several takes grades the session against each: the session cost is the mean over
// the takes (in either order), the limb scores are those of the nearest take, for a user who moves
// much as the second take does the second's.
TEST(GradingStage, GradesAgainstEveryTakeTheCostTheMeanTheScoresTheNearests) {
  const std::vector<Skeleton> first = test::perform(test::armRaise, 150);
  // The second take raises the arms and holds them up (the first half of the first's movement);
  // the user does the same, a little further, and is a little shorter.
  const std::vector<Skeleton> second =
      test::perform(test::armRaise, 140, 1.75f, [](float t) { return 0.5f * t; });
  const std::vector<Skeleton> user =
      test::perform(test::armRaise, 145, 1.70f, [](float t) { return 0.6f * t; });
  LimbScores scores{};
  auto sessionCost = [&](std::vector<std::vector<Skeleton>> takes) {
    Routine r = armRaiseRoutine();
    r.frames = takes.front();
    r.moreTakes.assign(takes.begin() + 1, takes.end());
    const std::vector<Routine> routines{r};
    GradingStage stage;
    EXPECT_TRUE(stage.configure(routines, 0));
    stage.reset();
    for (const Skeleton& s : user) stage.push(s);
    stage.finish();
    scores = stage.limbScores();
    return stage.sessionCost();
  };
  const float firstOnly = sessionCost({first});
  const float secondOnly = sessionCost({second});
  const LimbScores secondScores = scores;
  const float both = sessionCost({first, second});
  EXPECT_LT(secondOnly, 0.5f * firstOnly);
  EXPECT_FLOAT_EQ(both, 0.5f * (firstOnly + secondOnly));
  EXPECT_EQ(scores, secondScores);
  EXPECT_FLOAT_EQ(sessionCost({second, first}), both);
  EXPECT_EQ(scores, secondScores);
}

// The session against a routine of three takes allocates nothing, per frame nor at finish()
// (the further takes are graded by replaying the kept session within configure()'s capacity).
TEST(GradingStage, SeveralTakesAllocateNothingFromTheFirstFrameToFinish) {
  if (!test::allocationCountingAvailable()) {
    GTEST_SKIP() << "allocation counting is unavailable under AddressSanitizer";
  }
  Routine r = armRaiseRoutine();
  r.moreTakes = {test::perform(test::armRaise, 140, 1.75f),
                 test::perform(test::armRaise, 160, 1.65f, [](float t) { return 0.9f * t; })};
  const std::vector<Routine> routines{r};
  GradingStage stage;
  ASSERT_TRUE(stage.configure(routines, 0));
  const std::vector<Skeleton> user =
      test::perform(test::armRaise, 145, 1.70f, [](float t) { return 0.8f * t; });
  stage.reset();
  {
    test::AllocationCounter counter;
    for (const Skeleton& s : user) stage.push(s);
    stage.finish();
    EXPECT_EQ(counter.count(), 0u);
  }
  // Every take was graded: the same session against the first alone costs otherwise.
  const std::vector<Routine> firstOnly{armRaiseRoutine()};
  GradingStage one;
  ASSERT_TRUE(one.configure(firstOnly, 0));
  one.reset();
  for (const Skeleton& s : user) one.push(s);
  one.finish();
  EXPECT_GT(stage.sessionCost(), 0.0f);
  EXPECT_NE(stage.sessionCost(), one.sessionCost());
}

}  // namespace
}  // namespace tandem::loop
