// The depth renderer against the pinhole model and the real sensor's disparity table
// (protocol facts §4.2, §4.3), the projector shadow's side, reproducibility, no allocation.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "alloc_counter.hpp"
#include "test_scene.hpp"
#include "virtual_kinect/disparity.hpp"

namespace tandem::virt {
namespace {

SceneBackground planeAt(float z) {
  SceneBackground bg;
  bg.planes[0] = {Vec3(0, 0, 1), z};  // camera-frame plane z = const
  bg.count = 1;
  return bg;
}

// The disparity model and its spot values are the driver's (tests/drivers/kinect_protocol_test.cpp).
TEST(Disparity, IsTheDriversTable) {
  const auto table = kinect::DepthTable::fromZeroPlane({});
  const auto t = rawToMmTable();
  EXPECT_TRUE(std::equal(t.begin(), t.end(), table.table().begin()));
}

TEST(DepthRenderer, PlaneAtKnownDistanceGivesItsMillimetresWithinOneStep) {
  const BodySurface none;
  for (float z : {0.8f, 1.5f, 2.4f, 3.6f}) {
    DepthRenderer r;
    r.configure(kinectV1Intrinsics(), SensorImperfections{}, 7);  // with noise and dropouts
    r.render(none, planeAt(z), 0);
    const double ideal = rawFromMm(z * 1000.0);
    const auto& table = r.table();
    const double step = mmFromRaw(std::ceil(ideal)) - mmFromRaw(std::floor(ideal));
    std::size_t valid = 0;
    double sum = 0;
    for (std::uint16_t mm : r.millimetres()) {
      if (mm == 0) continue;
      ++valid;
      sum += mm;
      ASSERT_LE(std::fabs(mm - z * 1000.0), 2.0 * step + 1.0) << "z " << z;
    }
    // The projector (at camera +x) does not reach the first f b / z columns; the rest reads
    // except for the sparse random dropouts.
    const int blind = static_cast<int>(std::ceil(r.intrinsics().fx * kProjectorBaseline / z));
    EXPECT_NEAR(static_cast<double>(valid),
                static_cast<double>((640 - blind) * 480) * (1.0 - SensorImperfections{}.randomDropout),
                0.002 * 640 * 480) << "z " << z;
    for (int v = 0; v < 480; v += 40)
      for (int u = 0; u < blind - 1; ++u) ASSERT_EQ(r.millimetres()[static_cast<std::size_t>(v * 640 + u)], 0);
    EXPECT_NEAR(sum / static_cast<double>(valid), z * 1000.0, 0.5 * step + 1.0) << "z " << z;
    // Without noise every pixel is the table entry of the rounded disparity.
    DepthRenderer exact;
    exact.configure(kinectV1Intrinsics(), test::idealSensor(), 7);
    exact.render(none, planeAt(z), 0);
    const auto expect = table[static_cast<std::size_t>(std::lround(ideal))];
    for (std::uint16_t mm : exact.millimetres()) ASSERT_EQ(mm, expect);
    for (std::uint16_t raw : exact.raw()) ASSERT_EQ(raw, std::lround(ideal));
  }
}

TEST(DepthRenderer, QuantisationStepsAreTheRealTablesAndGrowWithDistanceSquared) {
  const BodySurface none;
  DepthRenderer r;
  Intrinsics small = kinectV1Intrinsics();
  small.width = 8;
  small.height = 8;
  small.cx = small.cy = 3.5f;
  r.configure(small, test::idealSensor(), 1);
  const auto& table = r.table();
  std::set<std::uint16_t> seen;
  for (int mm = 600; mm <= 3900; ++mm) {
    r.render(none, planeAt(static_cast<float>(mm) / 1000.0f), 0);
    seen.insert(r.millimetres()[0]);
  }
  // Every distinct output is a table entry, and consecutive outputs are consecutive entries.
  std::vector<std::uint16_t> values(seen.begin(), seen.end());
  std::size_t idx = 0;
  while (table[idx] != values.front()) ++idx;
  for (std::size_t k = 0; k < values.size(); ++k, ++idx) ASSERT_EQ(values[k], table[idx]) << k;
  // The step near 1 m against near 3 m: about (3/1)^2.
  auto stepNear = [&](std::uint16_t mm) {
    const auto it = seen.lower_bound(mm);
    return static_cast<double>(*std::next(it) - *it);
  };
  const double ratio = stepNear(3000) / stepNear(1000);
  EXPECT_GT(ratio, 7.0);
  EXPECT_LT(ratio, 11.0);
}

TEST(DepthRenderer, OutOfRangeIsNoReading2047) {
  const BodySurface none;
  DepthRenderer r;
  r.configure(kinectV1Intrinsics(), test::idealSensor(), 1);
  for (float z : {0.3f, 4.5f}) {
    r.render(none, planeAt(z), 0);
    for (std::uint16_t raw : r.raw()) ASSERT_EQ(raw, kRawNoReading);
    for (std::uint16_t mm : r.millimetres()) ASSERT_EQ(mm, 0);
  }
}

TEST(DepthRenderer, SpherePixelsFollowThePinholeModel) {
  BodySurface s;
  s.spheres[0] = {Vec3(0.3f, -0.2f, 2.0f), 0.15f, BodyPart::Head};
  s.sphereCount = 1;
  DepthRenderer r;
  const Intrinsics in = kinectV1Intrinsics();
  r.configure(in, test::idealSensor(), 1);
  r.render(s, planeAt(3.5f), 0);
  float u = 0, v = 0;
  ASSERT_TRUE(projectCamera(in, s.spheres[0].centre, u, v));
  const int iu = static_cast<int>(std::lround(u)), iv = static_cast<int>(std::lround(v));
  const auto at = [&](int x, int y) { return r.millimetres()[static_cast<std::size_t>(y * in.width + x)]; };
  EXPECT_NEAR(at(iu, iv), 1850.0, 7.0);  // the front of the sphere, within a step (~10 mm)
  EXPECT_EQ(r.parts()[static_cast<std::size_t>(iv * in.width + iu)], BodyPart::Head);
  // Silhouette radius along the row: about f r / sqrt(z^2 - r^2).
  int right = iu;
  while (r.parts()[static_cast<std::size_t>(iv * in.width + right + 1)] == BodyPart::Head) ++right;
  const double expected = in.fx * 0.15 / std::sqrt(2.0 * 2.0 - 0.15 * 0.15);
  EXPECT_NEAR(static_cast<float>(right) - u, expected, 2.5);
}

TEST(DepthRenderer, ProjectorShadowFallsOnTheSideAwayFromTheProjector) {
  // A pole in front of a wall: the projector sits at camera +x, so the wall behind the pole's
  // left edge (smaller u) gets no pattern; the right edge has readings up to the silhouette.
  BodySurface s;
  for (int k = 0; k < 40; ++k) s.spheres[s.sphereCount++] = {Vec3(0, -0.4f + 0.02f * static_cast<float>(k), 1.5f), 0.05f, BodyPart::ForearmLeft};
  SensorImperfections imp = test::idealSensor();
  imp.projectorShadow = true;
  DepthRenderer r;
  const Intrinsics in = kinectV1Intrinsics();
  r.configure(in, imp, 1);
  r.render(s, planeAt(3.0f), 0);
  const int v = 240;
  const auto row = r.millimetres().subspan(static_cast<std::size_t>(v * in.width), static_cast<std::size_t>(in.width));
  int left = 320, right = 320;
  while (r.parts()[static_cast<std::size_t>(v * in.width + left - 1)] != BodyPart::None) --left;
  while (r.parts()[static_cast<std::size_t>(v * in.width + right + 1)] != BodyPart::None) ++right;
  int shadowLeft = 0, shadowRight = 0;
  for (int u = left - 1; u > left - 60 && row[static_cast<std::size_t>(u)] == 0; --u) ++shadowLeft;
  for (int u = right + 1; u < right + 60 && row[static_cast<std::size_t>(u)] == 0; ++u) ++shadowRight;
  // Width on the wall: f b (1/z_pole - 1/z_wall), the pole's front at 1.45 m.
  const double expected = in.fx * kProjectorBaseline * (1.0 / 1.5 - 1.0 / 3.0);
  EXPECT_NEAR(shadowLeft, expected, 3.0);
  EXPECT_EQ(shadowRight, 0);
  // And the body itself keeps its readings.
  EXPECT_NE(row[320], 0);
}

TEST(VirtualKinect, SameSeedSameFramesOtherSeedOtherNoise) {
  auto run = [](std::uint64_t seed, std::uint64_t personSeed) {
    ManualClock clock;
    auto perf = std::make_shared<Performance>(exerciseClip(Exercise::Marching, false),
                                              PersonVariation::fromSeed(personSeed));
    VirtualRoom room(perf, clock);
    VirtualKinectOptions o;
    o.placement = *namedPlacement("front");
    o.seed = seed;
    VirtualKinect k(room, o);
    std::vector<std::uint16_t> all;
    for (std::uint64_t f = 0; f < 40; f += 7) {
      k.renderFrame(f);
      all.insert(all.end(), k.renderer().raw().begin(), k.renderer().raw().end());
    }
    return all;
  };
  EXPECT_EQ(run(5, 3), run(5, 3));
  EXPECT_NE(run(5, 3), run(6, 3));
  EXPECT_NE(run(5, 3), run(5, 4));
}

TEST(VirtualKinect, RenderingAFrameDoesNotAllocate) {
  if (!tandem::test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable (sanitizer)";
  ManualClock clock;
  auto perf = std::make_shared<Performance>(exerciseClip(Exercise::HorseMane, false),
                                            PersonVariation::fromSeed(2));
  VirtualRoom room(perf, clock);
  VirtualKinectOptions o;
  o.placement = *namedPlacement("left45");
  VirtualKinect k(room, o);
  DepthImage img;
  img.configure(k.intrinsics());
  Skeleton sk;
  ASSERT_TRUE(k.start());
  k.renderFrame(0);
  std::size_t allocations = 0;
  {
    tandem::test::AllocationCounter counter;
    for (int f = 1; f < 30; ++f) {
      clock.set(f * kFramePeriodUs + 10);
      (void)k.takeLatest(img);
      (void)k.takeLatest(sk);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(img.sequence, 29u);
  EXPECT_EQ(img.timestampUs, 29 * kFramePeriodUs);
}

TEST(VirtualKinect, SensorsShareOneClockWithSkewAndCountDrops) {
  ManualClock clock;
  auto perf = std::make_shared<Performance>(exerciseClip(Exercise::BarCurl, false),
                                            PersonVariation::fromSeed(1));
  VirtualRoom room(perf, clock);
  VirtualKinectOptions a, b;
  a.placement = *namedPlacement("front");
  b.placement = *namedPlacement("left45");
  b.skewUs = 9000;
  Intrinsics small = kinectV1Intrinsics();
  small.width = 160;
  small.height = 120;
  small.fx = small.fy = small.fx / 4;
  small.cx = 79.5f;
  small.cy = 59.5f;
  a.intrinsics = b.intrinsics = small;
  VirtualKinect ka(room, a), kb(room, b);
  ASSERT_TRUE(ka.start());
  ASSERT_TRUE(kb.start());
  DepthImage ia, ib;
  ia.configure(small);
  ib.configure(small);
  clock.set(5000);
  EXPECT_TRUE(ka.takeLatest(ia));
  EXPECT_FALSE(kb.takeLatest(ib));  // its first frame is due at 9 ms
  EXPECT_FALSE(ka.takeLatest(ia));  // nothing new yet
  clock.set(3 * kFramePeriodUs + 9500);
  EXPECT_TRUE(ka.takeLatest(ia));
  EXPECT_TRUE(kb.takeLatest(ib));
  EXPECT_EQ(ia.timestampUs, 3 * kFramePeriodUs);
  EXPECT_EQ(ib.timestampUs, 3 * kFramePeriodUs + 9000);
  EXPECT_EQ(ka.counters().dropped, 2u);  // frames 1 and 2 were never taken
  // Same person, same instant: the room joints agree between sensors at equal times.
  EXPECT_TRUE(ka.truth().room[3].isApprox(room.jointsAt(ia.timestampUs)[3]));
}

}  // namespace
}  // namespace tandem::virt
