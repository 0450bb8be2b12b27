// The model's depth (core/tracking/visibility.hpp) and the tracker's output with points that
// project far outside the image or not at all: nothing is drawn or seen there, and no float is
// converted to an int it does not fit (undefined behaviour); the tracker never reports a
// non-finite joint, whatever the depth.

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/tracking/body_tracker.hpp"
#include "core/tracking/visibility.hpp"

namespace tandem::tracking {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

ModelDepth smallView(Intrinsics& in) {
  in = Intrinsics{320, 240, 285.63f, 285.63f, 160.0f, 120.0f};
  ModelDepth view;
  view.configure(in, 2, 160, 120);
  return view;
}

std::size_t drawnCells(const ModelDepth& view) {
  std::size_t n = 0;
  for (std::size_t c = 0; c < 160u * 120u; ++c) n += view.frontPart(c) != ModelDepth::kNone;
  return n;
}

TEST(ModelDepth, FarOffAndNonFinitePointsAreOutsideTheView) {
  Intrinsics in;
  ModelDepth view = smallView(in);
  int gx = -7, gy = -7;
  // 1e30 m sideways at 2 m projects to ~1e32 pixels: beyond any int.
  for (const Vec3& p : {Vec3(1e30f, 0, 2), Vec3(-1e30f, 1e30f, 2), Vec3(kNaN, 0, 2),
                        Vec3(0, kNaN, 2), Vec3(0, 0, kNaN), Vec3(kInf, 0, 2), Vec3(0, 0, kInf)}) {
    EXPECT_FALSE(view.cellOf(p, gx, gy)) << p.transpose();
    EXPECT_FALSE(view.inView(p, 0)) << p.transpose();
  }
  EXPECT_TRUE(view.cellOf(Vec3(0, 0, 2), gx, gy));
  EXPECT_EQ(gx, 80);
  EXPECT_EQ(gy, 60);
}

TEST(ModelDepth, AFarOffCapsuleDrawsOnlyWhereItCrossesTheView) {
  Intrinsics in;
  ModelDepth view = smallView(in);
  // Entirely off to one side, or undefined: nothing drawn.
  view.addCapsule(2, Vec3(1e30f, 0, 2), Vec3(2e30f, 0, 2), 0.05f);
  view.addCapsule(3, Vec3(kNaN, 0, 2), Vec3(0, 0, 2), 0.05f);
  view.addCapsule(4, Vec3(0, 0, 2), Vec3(kInf, 0, 2), 0.05f);
  EXPECT_EQ(drawnCells(view), 0u);
  // From the image's centre to 1e8 m sideways (1.4e10 pixels, beyond an int): drawn inside the
  // view, clipped at its edge.
  view.addCapsule(5, Vec3(0, 0, 2), Vec3(1e8f, 0, 2), 0.05f);
  EXPECT_GT(drawnCells(view), 0u);
  EXPECT_EQ(view.frontPart(60u * 160u + 80u), 5);
  view.clear();
  EXPECT_EQ(drawnCells(view), 0u);
}

TEST(BodyTracker, NeverReportsANonFiniteJoint) {
  // Hostile depth: a person-sized block at 2 m, then noise, saturated values, a single pixel,
  // stripes; every joint reported is finite whatever the fit makes of it.
  TrackerConfig config;
  config.intrinsics = Intrinsics{320, 240, 285.63f, 285.63f, 160.0f, 120.0f};
  auto tracker = BodyTracker::create(config);
  ASSERT_TRUE(tracker);
  std::vector<std::uint16_t> depth(320 * 240, 0);
  std::uint32_t seed = 12345;
  auto next = [&] {
    seed = seed * 1664525u + 1013904223u;
    return seed >> 8;
  };
  for (int k = 0; k < 60; ++k) {
    for (int v = 0; v < 240; ++v)
      for (int u = 0; u < 320; ++u) {
        std::uint16_t d = 0;
        const bool block = u > 130 && u < 190 && v > 40 && v < 220;
        switch (k / 10) {
          case 0:
            d = block ? 2000 : 0;
            break;
          case 1:
            d = block ? static_cast<std::uint16_t>(1500 + next() % 1000) : 0;
            break;
          case 2:
            d = static_cast<std::uint16_t>(next() % 8000);
            break;
          case 3:
            d = block ? 65535 : 0;
            break;
          case 4:
            d = (u == 160 && v == 120) ? 2000 : 0;
            break;
          default:
            d = (u / 4) % 2 ? static_cast<std::uint16_t>(800 + 10 * v) : 0;
            break;
        }
        depth[static_cast<std::size_t>(v * 320 + u)] = d;
      }
    const Skeleton& s = tracker->track(
        {depth, config.intrinsics, k * 33'333LL, static_cast<std::uint32_t>(k)}, std::nullopt);
    for (std::size_t j = 0; j < kJointCount; ++j)
      ASSERT_TRUE(s.position[j].allFinite()) << "frame " << k << " joint " << jointName(j);
  }
}

}  // namespace
}  // namespace tandem::tracking
