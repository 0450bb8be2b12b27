// The kiosk keeps its calibration under the sensors it was made with (SPEC §5): their serials,
// ports and gravity as they were when the solve was asked, not as the kiosk found them at start.
// A sensor swapped on its port between start and calibration is stored as the newcomer, so the
// next start with the old sensor back asks for calibration instead of trusting one made for
// another; the same sensors at the next start reuse it.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "app/kiosk_assembly.hpp"
#include "calibration/calibration_store.hpp"
#include "demo/scripted_input.hpp"
#include "kiosk_harness.hpp"

namespace tandem::app {
namespace {

constexpr std::int64_t kS = 1'000'000;

// The demo's two virtual Kinects (front, left45) around a person standing ready, drawn
// off-screen, the calibration kept in `state`.
KioskPlan planIn(const std::string& state, loop::InputPort* script) {
  KioskPlan plan;
  config::SensorConfig front, left;
  front.kind = left.kind = config::SensorKind::Virtual;
  front.placement = "front";
  left.placement = "left45";
  plan.sensors = {front, left};
  const demo::DemoOptions demo = test::quickDemo(false);
  plan.scene.exercise = demo.exercise;
  plan.scene.person = demo.person;
  plan.scene.intrinsics = demo.sensorIntrinsics;
  plan.display.where = DisplayPlan::Where::Offscreen;
  plan.display.offscreenSize = demo.size;
  if (script) plan.inputs = {script};
  plan.calibrationDir = state;
  return plan;
}

struct Said {
  Report report() {
    return [this](service::LogLevel, const std::string& m) { lines.push_back(m); };
  }
  bool any(const std::string& part) const {
    for (const auto& l : lines)
      if (l.find(part) != std::string::npos) return true;
    return false;
  }
  std::vector<std::string> lines;
};

class CalibrationIdentity : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!test::haveEgl()) GTEST_SKIP() << "no off-screen EGL here";
  }

  // Starts the kiosk, lets `beforeCalibrating` act on its sensors, presses start and runs until
  // the kiosk is calibrated (the calibration is then stored as the kiosk stops).
  template <class Act>
  void calibrate(Act beforeCalibrating) {
    demo::ScriptedInput script;
    Said said;
    auto kiosk = Kiosk::assemble(clock_, routines_, planIn(state_, &script), said.report());
    ASSERT_TRUE(kiosk) << kiosk.error().message;
    loop::FrameLoop& fl = (*kiosk)->loop();
    ASSERT_FALSE(fl.kiosk().calibrated()) << "nothing was stored yet";
    beforeCalibrating((*kiosk)->sensors());
    script.add(clock_.nowUs() + kS / 2, kiosk::Button::Start);
    ASSERT_TRUE(fl.start());
    const std::int64_t until = clock_.nowUs() + 60 * kS;
    while (!fl.kiosk().calibrated() && clock_.nowUs() < until) fl.step();
    fl.stop();
    ASSERT_TRUE(fl.kiosk().calibrated()) << "the kiosk did not calibrate";
  }

  // A second start with the sensors the configuration opens (those at the first start).
  bool calibratedAtNextStart(Said& said) {
    auto kiosk = Kiosk::assemble(clock_, routines_, planIn(state_, nullptr), said.report());
    EXPECT_TRUE(kiosk) << kiosk.error().message;
    return kiosk && (*kiosk)->loop().kiosk().calibrated();
  }

  loop::SimulatedClock clock_;
  std::vector<Routine> routines_{test::standingRoutine("stand", 60)};
  std::string state_ = test::scratchDir(
      ::testing::UnitTest::GetInstance()->current_test_info()->name());
};

TEST_F(CalibrationIdentity, ASensorSwappedBeforeCalibratingIsStoredAsTheNewcomer) {
  std::string frontSerial, frontPort, leftPortAtStart;
  calibrate([&](sources::SensorSet& sensors) {
    sensors.sources[0]->identityNow(frontSerial, frontPort);
    leftPortAtStart = sensors.sources[1]->info().bus;
    sensors.scene->sensor(1).replaceWith("virtual-left45-newcomer");
  });

  auto stored = calibration::CalibrationStore(state_).load();
  ASSERT_TRUE(stored) << stored.error().message;
  ASSERT_EQ(stored->sensors.size(), 2u);
  EXPECT_EQ(stored->sensors[0].serial, frontSerial);
  EXPECT_EQ(stored->sensors[0].port, frontPort);
  EXPECT_EQ(stored->sensors[1].serial, "virtual-left45-newcomer")
      << "stored under the sensor found at start";
  EXPECT_EQ(stored->sensors[1].port, leftPortAtStart);

  // The sensor of the first start is back on that port: the calibration is not its own.
  Said said;
  EXPECT_FALSE(calibratedAtNextStart(said)) << "trusted a calibration made for another sensor";
  EXPECT_TRUE(said.any("calibration not reused: sensor 2 is another one"));
}

TEST_F(CalibrationIdentity, TheSameSensorsAtTheNextStartReuseIt) {
  calibrate([](sources::SensorSet&) {});
  Said said;
  EXPECT_TRUE(calibratedAtNextStart(said));
  EXPECT_TRUE(said.any("calibration reused from"));
}

}  // namespace
}  // namespace tandem::app
