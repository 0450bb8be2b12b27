// The evaluation's movement quality (firmware/src/eval/movement_quality.hpp) on made-up
// profiles whose smoothness is known: a minimum-jerk movement (Flash and Hogan 1985), the same
// movement broken into two by a hesitation, and still joints with more or less jitter.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "eval/movement_quality.hpp"

namespace tandem::eval {
namespace {

// The minimum-jerk speed of a movement of amplitude a over duration d, at time t in [0, d].
float minimumJerkSpeed(float a, float d, float t) {
  const float s = t / d;
  return a / d * 30 * s * s * (1 - s) * (1 - s);
}

// The position along a minimum-jerk movement: 10 s^3 - 15 s^4 + 6 s^5.
float minimumJerkPosition(float a, float s) {
  s = std::clamp(s, 0.0f, 1.0f);
  return a * s * s * s * (10 - 15 * s + 6 * s * s);
}

std::vector<float> oneMovement(float a, float d, float hz) {
  std::vector<float> v;
  for (int i = 0; i <= int(d * hz); ++i) v.push_back(minimumJerkSpeed(a, d, float(i) / hz));
  return v;
}

// Two minimum-jerk halves one after the other, the speed falling to nearly nothing between them.
std::vector<float> hesitantMovement(float a, float d, float hz) {
  auto v = oneMovement(a / 2, d / 2, hz);
  const auto second = v;
  v.insert(v.end(), second.begin() + 1, second.end());
  return v;
}

TEST(GradingEvalQuality, SparcOfAMinimumJerkMovementIsItsPublishedValue) {
  // Balasubramanian et al. 2015 (fig. 3): about -1.4 for one minimum-jerk movement, whatever
  // its amplitude and duration.
  const float smooth = spectralArcLength(oneMovement(0.5f, 1.5f, 30), 30);
  EXPECT_NEAR(smooth, -1.41f, 0.05f);
  EXPECT_NEAR(spectralArcLength(oneMovement(2.0f, 3.0f, 30), 30), smooth, 0.03f);
}

TEST(GradingEvalQuality, AHesitationLowersSparcAndAddsASpeedPeak) {
  const auto smooth = oneMovement(0.5f, 1.5f, 30), hesitant = hesitantMovement(0.5f, 1.5f, 30);
  EXPECT_LT(spectralArcLength(hesitant, 30), spectralArcLength(smooth, 30) - 0.3f);
  EXPECT_EQ(speedPeaks(smooth), 1u);
  EXPECT_EQ(speedPeaks(hesitant), 2u);
  // A ripple of 5 % of the peak speed is no peak.
  auto ripple = smooth;
  ripple[ripple.size() / 4] += 0.05f * *std::ranges::max_element(smooth);
  EXPECT_EQ(speedPeaks(ripple), 1u);
}

TEST(GradingEvalQuality, LdljOfAMinimumJerkMovementIsDimensionless) {
  // Analytically -ln(720 / 1.875^2) = -5.32 (the minimum-jerk profile's jerk integral and peak).
  const auto velocityOf = [](float a, float d) {
    std::vector<Vec3> v;
    for (float s : oneMovement(a, d, 100)) v.emplace_back(s, 0, 0);
    return v;
  };
  const float ldlj = logDimensionlessJerk(velocityOf(0.5f, 1.5f), 100);
  EXPECT_NEAR(ldlj, -std::log(720.0f / (1.875f * 1.875f)), 0.15f);
  EXPECT_NEAR(logDimensionlessJerk(velocityOf(1.5f, 3.0f), 100), ldlj, 0.05f);
  std::vector<Vec3> hesitant;
  for (float s : hesitantMovement(0.5f, 1.5f, 100)) hesitant.emplace_back(s, 0, 0);
  EXPECT_LT(logDimensionlessJerk(hesitant, 100), ldlj - 0.5f);
}

// Three lifts of both wrists (0.5 m up in 1.5 s, 1 s of rest), head and ankles still with a
// jitter of the given size; optionally each lift with a hesitation halfway.
std::vector<Skeleton> lifts(bool hesitate, float jitterM) {
  std::vector<Skeleton> frames;
  const float hz = 30, lift = 1.5f, rest = 1.0f;
  const int perCycle = int((2 * lift + 2 * rest) * hz);
  for (int i = 0; i < 3 * perCycle; ++i) {
    const float t = float(i % perCycle) / hz;
    float s = 0;  // the share of the lift: up, rest, down, rest
    if (t < lift)
      s = t / lift;
    else if (t < lift + rest)
      s = 1;
    else if (t < 2 * lift + rest)
      s = 1 - (t - lift - rest) / lift;
    float height = minimumJerkPosition(0.5f, s);
    if (hesitate)
      height = s < 0.5f ? minimumJerkPosition(0.25f, 2 * s)
                        : 0.25f + minimumJerkPosition(0.25f, 2 * s - 1);
    Skeleton k;
    k.timestampUs = std::int64_t(i) * 33'333;
    for (auto& p : k.position) p = Vec3(0, 1, 2);
    k[index(Joint::WristLeft)] = Vec3(-0.3f, 0.8f + height, 2);
    k[index(Joint::WristRight)] = Vec3(0.3f, 0.8f + height, 2);
    const float wobble = (i % 2 ? 1.0f : -1.0f) * jitterM;
    k[index(Joint::Head)] = Vec3(wobble, 1.6f, 2);
    k[index(Joint::AnkleLeft)] = Vec3(-0.1f + wobble, 0.1f, 2);
    k[index(Joint::AnkleRight)] = Vec3(0.1f - wobble, 0.1f, 2);
    k.state.fill(TrackingState::Tracked);
    frames.push_back(k);
  }
  return frames;
}

TEST(GradingEvalQuality, TheExpertAgainstItselfIsNoWorse) {
  const auto expert = lifts(false, 0.002f);
  const MovementQuality q = qualityAgainstExpert(expert, expert);
  EXPECT_FLOAT_EQ(q.sparc, 0);
  EXPECT_FLOAT_EQ(q.ldlj, 0);
  EXPECT_FLOAT_EQ(q.peaks, 0);
  EXPECT_FLOAT_EQ(q.stillJitter, 0);
}

TEST(GradingEvalQuality, HesitantLiftsAndJitteryStillJointsCostAgainstTheExpert) {
  const auto expert = lifts(false, 0.002f);
  const MovementQuality hesitant = qualityAgainstExpert(expert, lifts(true, 0.002f));
  EXPECT_GT(hesitant.sparc, 0.1f);
  EXPECT_GT(hesitant.ldlj, 0.3f);
  EXPECT_NEAR(hesitant.peaks, std::log(2.0f), 1e-5f);  // two movement units per lift for one
  EXPECT_NEAR(hesitant.stillJitter, 0, 1e-3f);
  const MovementQuality jittery = qualityAgainstExpert(expert, lifts(false, 0.006f));
  EXPECT_NEAR(jittery.sparc, 0, 1e-3f);
  EXPECT_NEAR(jittery.stillJitter, std::log(3.0f), 0.1f);  // three times the expert's
}

}  // namespace
}  // namespace tandem::eval
