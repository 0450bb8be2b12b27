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

// A replayed sensor that can go silent (unplugged: its frames are taken and thrown away) and
// whose accelerometer reads a gravity the test sets.
class MovableSource final : public FrameSource {
 public:
  MovableSource(std::vector<Skeleton> frames, const Clock& clock)
      : inner_(std::move(frames), {"replay", "b", "b"}, clock, true) {}
  const SensorInfo& info() const override { return inner_.info(); }
  SourceLevel level() const noexcept override { return inner_.level(); }
  Intrinsics intrinsics() const noexcept override { return inner_.intrinsics(); }
  Result<void> start() override { return inner_.start(); }
  void stop() noexcept override { inner_.stop(); }
  int readyFd() const noexcept override { return inner_.readyFd(); }
  std::int64_t nextDueUs(std::int64_t nowUs) const noexcept override {
    return inner_.nextDueUs(nowUs);
  }
  bool take(SensorFrame& out) noexcept override { return inner_.take(out) && !away; }
  SensorCounters counters() const noexcept override { return inner_.counters(); }
  std::optional<Vec3> gravity() const noexcept override { return gravityNow; }
  bool away = false;
  Vec3 gravityNow = kGravity;

 private:
  sources::ReplaySource inner_;
};

// The gravity of a sensor tilted forward by this much.
Vec3 tilted(float degrees) {
  return Eigen::AngleAxisf(degrees * 3.14159265f / 180.0f, Vec3::UnitX()) * kGravity;
}

struct Room {
  explicit Room(SimulatedClock& c)
      : clock(c),
        a(test::standingRecording(300), {"replay", "a", "a"}, c, true),
        b(test::standingRecording(300), c) {}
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
  MovableSource b;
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
  const FrameLoop& fl = *room.loop;
  EXPECT_FALSE(fl.kiosk().calibrated()) << "the next start would not calibrate";
  EXPECT_EQ(fl.kiosk().state(), kiosk::State::Message);
  EXPECT_EQ(fl.kiosk().messageTopic(), kiosk::MessageTopic::Recalibrate);
  EXPECT_EQ(fl.kiosk().messageSensor(), 1u);
  const auto* m = std::get_if<display::MessageScreen>(&fl.currentScreen());
  ASSERT_NE(m, nullptr);
  EXPECT_NE(m->title.find("moved or replaced"), std::string::npos) << m->title;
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
