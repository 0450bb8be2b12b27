// The live repetition count's tally off the loop (loop/repetition_tally.hpp; run under
// ThreadSanitizer by the tsan presets with the other workers): a tally is the count the session
// would end with on the poses handed over so far, in however many handoffs; a tally of a session
// ended is never taken in the next one, whose tally starts from its own first pose.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <thread>
#include <vector>

#include "core/own_repetitions.hpp"
#include "core/repetitions.hpp"
#include "loop/repetition_tally.hpp"

namespace tandem::loop {
namespace {

// The left forearm swung from down towards the front and back over 30 frames, with 10 frames of
// rest either side, once per amplitude (degrees).
std::vector<JointDirections> swings(std::initializer_list<double> amplitudes) {
  std::vector<JointDirections> out;
  for (double a : amplitudes)
    for (int t = 0; t < 50; ++t) {
      const double phase = t < 10 || t >= 40 ? 0.0 : (t - 10) / 30.0;
      const double angle =
          a * std::numbers::pi / 180.0 * 0.5 * (1 - std::cos(2 * std::numbers::pi * phase));
      JointDirections pose = zeroJoints();
      pose[index(Joint::WristLeft)] = Vec3(0.0f, -float(std::cos(angle)), -float(std::sin(angle)));
      pose[index(Joint::ShoulderLeft)] = Vec3(-1.0f, 0.0f, 0.0f);
      out.push_back(pose);
    }
  return out;
}

RepetitionModel swingExpert() {
  RepetitionModel m;
  m.returnDistance = kExpertReturnShare * 1.5f;  // a swing's furthest pose, as the expert's
  return m;
}

// What the session would end with on these poses (the tally done on the caller's thread).
std::size_t endingCount(const RepetitionModel& m, std::size_t expertCount,
                        const std::vector<JointDirections>& poses) {
  OwnMotion own;
  own.configure(poses.size());
  for (const JointDirections& p : poses) own.push(p);
  return reconciledCount(m, expertCount, own.repeats(true), true);
}

// Offers the poses pending to an idle worker. The loop only tries the lock (it never waits), so
// an offer can find it taken for a moment though the worker is idle (the worker rechecking its
// wait, or a try-lock failing spuriously, as std::mutex allows and qemu-user shows); the loop
// then offers again at the next tally, and so does this, within `within`.
bool offerToIdle(RepetitionTally& tally, const RepetitionModel& model,
                 std::chrono::milliseconds within = std::chrono::seconds(10)) {
  const auto until = std::chrono::steady_clock::now() + within;
  do {
    if (tally.offer(model, 0)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  } while (std::chrono::steady_clock::now() < until);
  return false;
}

std::optional<std::size_t> awaitTally(RepetitionTally& tally,
                                      std::chrono::milliseconds within = std::chrono::seconds(10)) {
  const auto until = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < until) {
    if (const auto n = tally.take()) return n;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return std::nullopt;
}

TEST(RepetitionTally, ATallyIsTheEndingCountOfThePosesHandedOverInEveryHandoff) {
  const RepetitionModel model = swingExpert();
  // Five swings: the whole ones of the person's own count, where the expert's saw none.
  const std::vector<JointDirections> poses = swings({90, 90, 90, 90, 90});
  ASSERT_GE(endingCount(model, 0, poses), 3u);
  RepetitionTally tally;
  tally.configure(kOwnMotionFrames);
  tally.begin();
  std::size_t handed = 0;
  for (std::size_t t = 0; t < poses.size(); ++t) {
    tally.push(poses[t]);
    if ((t + 1) % 50 != 0) continue;
    ASSERT_TRUE(offerToIdle(tally, model)) << "the worker is idle between tallies";
    const auto n = awaitTally(tally);
    ASSERT_TRUE(n) << "no tally after " << t + 1 << " poses";
    const std::vector<JointDirections> sofar(poses.begin(), poses.begin() + long(t + 1));
    EXPECT_EQ(*n, endingCount(model, 0, sofar)) << "after " << t + 1 << " poses";
    ++handed;
  }
  EXPECT_EQ(handed, 5u);
  EXPECT_FALSE(tally.take()) << "a tally is taken once";
}

TEST(RepetitionTally, ATallyOfASessionEndedIsDroppedAndTheNextStartsAfresh) {
  const RepetitionModel model = swingExpert();
  RepetitionTally tally;
  tally.configure(kOwnMotionFrames);
  tally.begin();
  for (const JointDirections& p : swings({90, 90, 90, 90})) tally.push(p);
  ASSERT_TRUE(offerToIdle(tally, model));
  tally.end();
  tally.begin();
  EXPECT_FALSE(awaitTally(tally, std::chrono::milliseconds(300)))
      << "the last session's tally was taken in this one";
  // The new session: two swings of its own, tallied without the four before.
  const std::vector<JointDirections> two = swings({90, 90});
  for (const JointDirections& p : two) tally.push(p);
  ASSERT_TRUE(offerToIdle(tally, model));
  const auto n = awaitTally(tally);
  ASSERT_TRUE(n);
  EXPECT_EQ(*n, endingCount(model, 0, two));
  EXPECT_LT(*n, 4u);
}

}  // namespace
}  // namespace tandem::loop
