// The session screen's view turns to each step's angle (display/view_angle.hpp) as the session
// reaches the step, smoothly, on a simulated clock.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "demo/scripted_input.hpp"
#include "display/samples.hpp"
#include "display/view_angle.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "sources/replay_source.hpp"

namespace tandem::loop {
namespace {

constexpr std::int64_t kS = 1'000'000;
constexpr std::int64_t kFrameUs = 33'333;

float wave(std::size_t k, std::size_t first) {
  return 0.5f - 0.5f * std::cos(2 * std::numbers::pi_v<float> * static_cast<float>(k - first) / 60.0f);
}

// Still for a second, then a lateral raise (step 1, 4 s), then the right arm raised forward
// (step 2, 4 s), then still.
Routine twoStepRoutine() {
  Routine r = test::standingRoutine("view", 330);
  for (std::size_t k = 0; k < r.frames.size(); ++k) {
    Skeleton s = display::samplePose(0, 0);
    if (k >= 30 && k < 150) s = display::samplePose(90 * wave(k, 30), 90 * wave(k, 30));
    if (k >= 150 && k < 270) {
      const Vec3 sh = s[index(Joint::ShoulderRight)];
      const float a = std::numbers::pi_v<float> / 2 * wave(k, 150);
      for (Joint j : {Joint::ElbowRight, Joint::WristRight, Joint::HandRight}) {
        const Vec3 d = s[index(j)] - sh;  // hanging straight down: turned forward (-z) and up
        s[index(j)] = sh + Vec3(d.x(), std::cos(a) * d.y(), std::sin(a) * d.y());
      }
    }
    s.timestampUs = r.frames[k].timestampUs;
    r.frames[k] = s;
  }
  r.steps = {{30, 149, "Raise your arms to the sides"}, {150, 269, "Raise your right arm forward"}};
  return r;
}

// The session screen's yaw on each frame of a session of routine, by the session's time.
struct YawSample {
  std::int64_t sinceStartUs;
  float yawDeg;
};

std::vector<YawSample> sessionYaws(const Routine& routine, std::int64_t forUs) {
  std::vector<Skeleton> user = test::standingRoutine("user", 900).frames;
  for (auto& s : user)
    for (auto& p : s.position) p.z() += 2.5f;
  SimulatedClock clock;
  sources::ReplaySource a(user, {"replay", "a", "a"}, clock, false);
  FrameSource* sources[] = {&a};
  std::vector<Routine> routines{routine};
  demo::ScriptedInput script;
  script.add(kS / 2, kiosk::Button::Start);
  InputPort* inputs[] = {&script};
  test::InstantScreen screen;
  LoopPorts ports;
  ports.sources = sources;
  ports.screen = &screen;
  ports.inputs = inputs;
  LoopSettings settings;
  settings.timings.countdownUs = 0;
  auto fl = FrameLoop::create(clock, ports, routines, settings);
  EXPECT_TRUE(fl) << fl.error().message;
  if (!fl) return {};
  Calibration c;
  c.sensorCount = 1;
  (*fl)->restoreCalibration(c, {});
  EXPECT_TRUE((*fl)->start());
  while ((*fl)->kiosk().state() != kiosk::State::Session && clock.nowUs() < 5 * kS) (*fl)->step();
  EXPECT_EQ((*fl)->kiosk().state(), kiosk::State::Session);
  const std::int64_t begun = clock.nowUs();
  std::vector<YawSample> out;
  while ((*fl)->kiosk().state() == kiosk::State::Session && clock.nowUs() < begun + forUs) {
    (*fl)->step();
    if (const auto* ses = std::get_if<display::SessionScreen>(&(*fl)->currentScreen()))
      out.push_back({clock.nowUs() - begun, ses->viewYawDeg});
  }
  (*fl)->stop();
  return out;
}

// The yaw last shown between two of the session's frames (NaN: none shown).
float yawBetween(const std::vector<YawSample>& samples, std::int64_t fromFrame, std::int64_t toFrame) {
  float yaw = NAN;
  for (const YawSample& s : samples)
    if (s.sinceStartUs > fromFrame * kFrameUs && s.sinceStartUs < toFrame * kFrameUs) yaw = s.yawDeg;
  return yaw;
}

TEST(FrameLoopView, TheSessionViewTurnsToEachStepsAngleWithoutJumping) {
  const auto samples = sessionYaws(twoStepRoutine(), 10 * kS);
  ASSERT_GT(samples.size(), 200u);
  EXPECT_FLOAT_EQ(yawBetween(samples, 0, 30), display::kThreeQuarterYawDeg) << "before the first step";
  EXPECT_FLOAT_EQ(yawBetween(samples, 130, 145), display::kMinViewYawDeg)
      << "a raise out to the sides: from near the front";
  EXPECT_FLOAT_EQ(yawBetween(samples, 250, 265), -display::kMaxViewYawDeg)
      << "the right arm forward: from the person's right";
  // From 25 to -65 degrees over half a second: a frame's turn at most 1.5 times its even share.
  float steepest = 0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const auto dt = static_cast<float>(samples[k].sinceStartUs - samples[k - 1].sinceStartUs);
    if (dt > 0) steepest = std::max(steepest, std::abs(samples[k].yawDeg - samples[k - 1].yawDeg) / dt * kFrameUs);
  }
  EXPECT_LT(steepest, 1.51f * 90.0f * kFrameUs / display::kViewTurnUs);
  EXPECT_GT(steepest, 0.0f);
}

TEST(FrameLoopView, ARoutineWithoutStepsIsSeenAtTheAngleOfAllOfIt) {
  Routine r = twoStepRoutine();
  r.steps.clear();
  for (std::size_t k = 30; k < 150; ++k) {  // forward raises only
    r.frames[k].position = r.frames[k + 120].position;
  }
  const auto samples = sessionYaws(r, 3 * kS);
  EXPECT_FLOAT_EQ(yawBetween(samples, 30, 60), -display::kMaxViewYawDeg);
}

}  // namespace
}  // namespace tandem::loop
