// Laying out a frame allocates nothing (SPEC §1, DESIGN.md "Memory"): counted with the allocation
// hook around many frames of every screen, after one warm-up frame each. What the GL driver does
// inside end() is the driver's (Mesa's llvmpipe allocates a few blocks per draw); it is measured
// and reported, not asserted.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "alloc_counter.hpp"
#include "display/offscreen_backend.hpp"
#include "display/renderer.hpp"
#include "display/samples.hpp"
#include "display/view_angle.hpp"
#include "tier_skip.hpp"

namespace tandem::display {
namespace {

TEST(RendererMemory, LayingOutFramesAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  constexpr Size kSize{320, 180};
  auto b = OffscreenBackend::create(kSize);
  if (!b) TANDEM_SKIP_OR_FAIL("display", "no off-screen EGL here: " << b.error().message);
  auto r = Renderer::create(kSize);
  ASSERT_TRUE(r) << r.error().message;
  const auto screens = sampleScreens();
  for (const auto& [name, screen] : screens) {  // warm-up
    ASSERT_TRUE((*b)->beginFrame());
    (*r)->render(screen, kSize);
    ASSERT_TRUE((*b)->present());
  }
  std::size_t ours = 0, driver = 0, frames = 0;
  for (int round = 0; round < 5; ++round) {
    // Both expert styles, both ways of seeing the skeletons (the warm-up drew the first).
    (*r)->setExpertStyle(round % 2 == 0 ? ExpertStyle::Beside : ExpertStyle::Ghost);
    (*r)->setView(round < 4 ? SkeletonView::ThreeQuarter : SkeletonView::Front);
    for (const auto& [name, screen] : screens) {
      (void)(*b)->beginFrame();
      {
        test::AllocationCounter counter;
        (*r)->record(screen, kSize);
        ours += counter.count();
      }
      {
        test::AllocationCounter counter;
        (*r)->end();
        (void)(*b)->present();
        driver += counter.count();
      }
      ASSERT_GT((*r)->lastFrame().quads, 0u) << name;
      ++frames;
    }
  }
  EXPECT_EQ(ours, 0u);
  RecordProperty("driver_allocations_per_frame", std::to_string(driver / frames));
  std::printf("GL driver: %zu allocations per frame (not ours)\n", driver / frames);
}

// The view's angle is chosen on the loop when a step starts, and eased every frame.
TEST(ViewAngleMemory, ChoosingAndEasingTheAngleAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  std::vector<Skeleton> frames;
  for (int f = 0; f < 60; ++f) frames.push_back(samplePose(static_cast<float>(f), 0));
  ViewYawEase ease;
  float sum = 0;
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    const auto yaw = viewYawForMotion(frames);
    if (yaw) ease.aim(*yaw, 0);
    for (std::int64_t t = 0; t < 600'000; t += 33'333) sum += ease.at(t);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace tandem::display
