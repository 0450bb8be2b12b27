// A sensor that comes back moved (its accelerometer's gravity turned since the calibration) voids
// the calibration: the screen asks for a new one and the next start calibrates first, instead of
// the sensor leaving the voting silently and for good. One that comes back where it was rejoins.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <optional>

#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "sources/replay_source.hpp"

namespace tandem::loop {
namespace {

constexpr std::int64_t kS = 1'000'000;
const Vec3 kGravity{0.0f, -9.81f, 0.0f};

// The gravity of a sensor tilted forward by this much.
Vec3 tilted(float degrees) {
  return Eigen::AngleAxisf(degrees * 3.14159265f / 180.0f, Vec3::UnitX()) * kGravity;
}

struct Room {
  explicit Room(SimulatedClock& c)
      : clock(c),
        a(test::standingRecording(300), {"replay", "a", "a"}, c, true),
        b(test::standingRecording(300), "b", c) {
    b.gravityNow = kGravity;
  }
  // Calibrated with each sensor's gravity then, as the store restores it; b then leaves and comes
  // back tilted by this much.
  void leaveAndReturnTilted(float degrees) {
    sensors = {&a, &b};
    ports.sources = sensors;
    ports.screen = &screen;
    auto fl = FrameLoop::create(clock, ports, routines, settings);
    ASSERT_TRUE(fl) << fl.error().message;
    loop = std::move(*fl);
    Calibration c;
    c.sensorCount = 2;
    const std::array<std::optional<Vec3>, 2> gravityThen{kGravity, kGravity};
    loop->restoreCalibration(c, gravityThen);
    ASSERT_TRUE(loop->start());
    stepFor(kS);
    ASSERT_TRUE(loop->kiosk().calibrated());
    ASSERT_TRUE(loop->presentMask() & 0b10u);
    b.away = true;
    stepFor(2 * kS);
    ASSERT_FALSE(loop->presentMask() & 0b10u) << "the silent sensor was not taken for lost";
    b.gravityNow = tilted(degrees);
    b.away = false;
    stepFor(kS);
    loop->stop();
  }
  void stepFor(std::int64_t us) {
    const std::int64_t until = clock.nowUs() + us;
    while (clock.nowUs() < until) loop->step();
  }

  SimulatedClock& clock;
  sources::ReplaySource a;
  test::ForwardingSource b;
  std::vector<FrameSource*> sensors;
  test::InstantScreen screen;
  std::vector<Routine> routines{test::standingRoutine("stand", 60)};
  LoopPorts ports;
  LoopSettings settings;  // moved: gravity turned by more than 3 degrees
  std::unique_ptr<FrameLoop> loop;
};

TEST(FrameLoop, ASensorThatComesBackMovedVoidsTheCalibrationAndTheScreenAsksForANewOne) {
  SimulatedClock clock;
  Room room(clock);
  room.leaveAndReturnTilted(10.0f);
  test::expectRecalibrationAskedFor(*room.loop, 1);
}

TEST(FrameLoop, ASensorThatComesBackWhereItWasRejoinsTheCalibration) {
  SimulatedClock clock;
  Room room(clock);
  room.leaveAndReturnTilted(1.0f);
  const FrameLoop& fl = *room.loop;
  EXPECT_TRUE(fl.kiosk().calibrated());
  EXPECT_TRUE(fl.presentMask() & 0b10u) << "the sensor did not rejoin";
  EXPECT_NE(fl.kiosk().messageTopic(), kiosk::MessageTopic::Recalibrate);
}

}  // namespace
}  // namespace tandem::loop
