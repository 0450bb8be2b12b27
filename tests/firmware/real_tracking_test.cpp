// Body tracking on real Kinect v1 depth against the Kinect SDK's own skeleton (tests tier `data`):
// UTD-MHAD's sequences, from TANDEM_SHARED_DATA; without them these tests skip, saying so.

#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "eval/tracking_real.hpp"

namespace tandem {
namespace {

namespace fs = std::filesystem;

#define REQUIRE_UTD_MHAD()                                          \
  const char* shared = std::getenv("TANDEM_SHARED_DATA");           \
  const fs::path dir = fs::path(shared ? shared : "") / "utd-mhad"; \
  if (!shared || !fs::is_directory(dir))                            \
  GTEST_SKIP() << "UTD-MHAD not found at '" << dir.string()         \
               << "' (set TANDEM_SHARED_DATA to the shared data folder)"

// Arm actions of a person standing still at first (swipe, wave): most joints lie within 10 cm of
// the SDK's, the still person's torso does not jitter, and every joint is finite.
TEST(RealTracking, StandingArmActionsFollowTheSdkSkeleton) {
  REQUIRE_UTD_MHAD();
  auto sequences = eval::listUtdMhad(dir.string(), {3}, {1, 3});
  ASSERT_TRUE(sequences) << sequences.error().message;
  ASSERT_EQ(sequences->size(), 4u);
  auto report = eval::evaluateRealTracking(*sequences);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_GT(report->frames, 100u);
  EXPECT_GT(report->all.ratio(), 0.80);
  for (std::size_t j = 0; j < kJointCount; ++j)
    EXPECT_TRUE(report->joints[j].meanOffsetM.allFinite()) << jointName(j);
}

// Arms reaching towards the sensor (push, boxing, catch, clap), every person: the hands lie well
// in front of the torso, where the fit alone left them hanging (46.4 % of wrists and hands within
// 10 cm); found from the depth in front of the torso, more than half are.
TEST(RealTracking, HandsReachingTowardsTheSensorAreFound) {
  REQUIRE_UTD_MHAD();
  auto sequences = eval::listUtdMhad(dir.string(), {}, {4, 13, 18, 20});
  ASSERT_TRUE(sequences) << sequences.error().message;
  ASSERT_EQ(sequences->size(), 32u);
  auto report = eval::evaluateRealTracking(*sequences);
  ASSERT_TRUE(report) << report.error().message;
  std::size_t frames = 0, within = 0;
  for (const Joint j : {Joint::WristLeft, Joint::HandLeft, Joint::WristRight, Joint::HandRight}) {
    frames += report->joints[index(j)].frames;
    within += report->joints[index(j)].within10;
  }
  EXPECT_GT(static_cast<double>(within) / static_cast<double>(frames), 0.50);
}

// A walk on the spot (subjects 1-2): the torso seen from the front, arms and legs swinging
// beside it, leaves its tilt to the fit; it must not drift (it leaned 30 degrees in half a
// second, the torso's frame-to-frame noise 2.3 cm against the SDK's 0.15 cm).
TEST(RealTracking, AWalkingTorsoStaysUpright) {
  REQUIRE_UTD_MHAD();
  auto sequences = eval::listUtdMhad(dir.string(), {1, 2}, {23});
  ASSERT_TRUE(sequences) << sequences.error().message;
  ASSERT_EQ(sequences->size(), 4u);
  auto report = eval::evaluateRealTracking(*sequences);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_LT(report->jitter.torsoM, 0.01);
  EXPECT_GT(report->all.ratio(), 0.78);
}

}  // namespace
}  // namespace tandem
