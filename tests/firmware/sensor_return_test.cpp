// A sensor that comes back (unplugged and plugged in again, or silent for a while) has its body
// tracker reset: whoever stands there now is found afresh, not fitted from the pose it last had.

#include <gtest/gtest.h>

#include "demo/demo_run.hpp"
#include "sources/virtual_scene.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"

namespace tandem::loop {
namespace {

constexpr std::int64_t kS = 1'000'000;

TEST(FrameLoop, ASensorThatComesBackHasItsTrackerStartAfresh) {
  SimulatedClock clock;
  sources::SceneOptions so;
  so.level = SourceLevel::Depth;
  auto scene = test::demoScene(clock, so);
  ASSERT_TRUE(scene);
  test::InstantScreen screen;
  LoopPorts ports;
  ports.sources = (*scene)->sources();
  ports.screen = &screen;
  std::vector<Routine> routines{test::standingRoutine("stand", 60)};
  auto fl = FrameLoop::create(clock, ports, routines, {});
  ASSERT_TRUE(fl) << fl.error().message;
  ASSERT_TRUE((*fl)->start());
  auto runFor = [&](std::int64_t us) {
    const std::int64_t until = clock.nowUs() + us;
    while (clock.nowUs() < until) (*fl)->step();
  };
  runFor(2 * kS);
  const auto* diag = (*fl)->tracking(1).diagnostics();
  ASSERT_NE(diag, nullptr);
  ASSERT_TRUE((*fl)->presentMask() & 0b10u);
  const std::uint64_t before = diag->reinitialisations;
  const std::uint64_t stayedBefore = (*fl)->tracking(0).diagnostics()->reinitialisations;
  ASSERT_GE(before, 1u) << "the tracker never found the person";

  (*scene)->sensor(1).setPresent(false);
  runFor(2 * kS);  // lost after a second without frames
  ASSERT_FALSE((*fl)->presentMask() & 0b10u) << "the silent sensor was not taken for lost";
  EXPECT_EQ(diag->reinitialisations, before);
  (*scene)->sensor(1).setPresent(true);
  // Each step tracks at most one frame per sensor: a fresh start shows in the frame it happens.
  bool startedAfresh = false;
  const std::int64_t until = clock.nowUs() + kS;
  while (clock.nowUs() < until) {
    (*fl)->step();
    startedAfresh = startedAfresh || diag->reinitialised;
  }
  (*fl)->stop();
  ASSERT_TRUE((*fl)->presentMask() & 0b10u) << "the sensor did not come back";
  ASSERT_TRUE(diag->personFound);
  // The person stood still throughout: kept, the tracker would have gone on from its old pose.
  EXPECT_TRUE(startedAfresh) << "the returning sensor's tracker was not reset";
  EXPECT_EQ((*fl)->tracking(0).diagnostics()->reinitialisations, stayedBefore)
      << "the sensor that stayed was reset too";
}

}  // namespace
}  // namespace tandem::loop
