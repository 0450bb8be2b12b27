// Person segmentation (core/tracking/segmentation.hpp): a person is found and nothing else is;
// an empty room gives no person; input with the background already removed works; a body cut
// across by dropped readings is one person; arms cut off at the armpit by missing depth stay the
// person's; a piece of wall beside a near person is not the person.

#include <gtest/gtest.h>

#include "tracking_scene.hpp"

namespace tandem::tracking {
namespace {

using namespace test;

// Share of the person's true pixels (the renderer's part labels) covered by the person's cells,
// and share of the person's cells that show the body.
void overlap(const Segmenter& seg, const DepthRenderer& r, double& recall, double& precision) {
  const int s = seg.stride();
  std::size_t truthCells = 0, hit = 0, person = 0, right = 0;
  for (int gy = 0; gy < seg.gridHeight(); ++gy) {
    for (int gx = 0; gx < seg.gridWidth(); ++gx) {
      const auto px = static_cast<std::size_t>(gy * s * r.intrinsics().width + gx * s);
      const bool body = r.parts()[px] != BodyPart::None && r.millimetres()[px] != 0;
      const bool p = seg.isPerson(gy * seg.gridWidth() + gx);
      truthCells += body;
      hit += body && p;
      person += p;
      right += body && p;
    }
  }
  recall = truthCells ? static_cast<double>(hit) / static_cast<double>(truthCells) : 0;
  precision = person ? static_cast<double>(right) / static_cast<double>(person) : 0;
}

// Over the scene's first five frames the segmenter's person covers the rendered body (recall)
// and little else (precision).
void expectThePersonFound(Segmenter& seg, Scene& scene) {
  for (std::uint64_t k = 0; k < 5; ++k) {
    ASSERT_TRUE(seg.segment(scene.frame(k), std::nullopt)) << "frame " << k;
    double recall = 0, precision = 0;
    overlap(seg, scene.sensor->renderer(), recall, precision);
    EXPECT_GT(recall, 0.85) << "frame " << k;
    EXPECT_GT(precision, 0.97) << "frame " << k;
  }
}

TEST(TrackingSegmentation, FindsThePersonAndNotTheRoom) {
  Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.7f, 1.0f}), sensorAt(0));
  Segmenter seg;
  seg.configure(kinectV1Intrinsics(), {});
  expectThePersonFound(seg, scene);
  EXPECT_TRUE(seg.floorFound());
  // The floor's normal is the room's up: in the camera frame of a level sensor, image up.
  EXPECT_GT(seg.up().dot(Vec3(0, -1, 0)), 0.98f);
}

// A person 1.9 m from the sensor, from the first frame (nothing is background yet): the back wall,
// cut by the person's shadow into pieces of a person's width and the view's full height, is no
// person. Taken for one (2.4 m^2 against the person's 0.4 m^2), the skeleton lay on the wall a
// metre behind the person, and stayed there (the region tracked last frame is preferred).
TEST(TrackingSegmentation, AWallBesideANearPersonIsNotThePerson) {
  Placement near = sensorAt(0);
  near.position.z() = 1.9f;
  Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.80f, 1.0f}), near);
  Segmenter seg;
  seg.configure(kinectV1Intrinsics(), {});
  expectThePersonFound(seg, scene);
}

TEST(TrackingSegmentation, EmptyRoomHasNobody) {
  EmptyRoom room(sensorAt(0));
  Segmenter seg;
  seg.configure(kinectV1Intrinsics(), {});
  for (std::uint64_t k = 0; k < 20; ++k)
    EXPECT_FALSE(seg.segment(room.frame(k), std::nullopt)) << "frame " << k;
}

TEST(TrackingSegmentation, BackgroundAlreadyRemoved) {
  Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.85f, 1.2f}), sensorAt(20));
  Segmenter seg;
  seg.configure(kinectV1Intrinsics(), {});
  std::vector<std::uint16_t> cut(640 * 480);
  for (std::uint64_t k = 0; k < 3; ++k) {
    const DepthFrameView f = scene.frame(k);
    const auto parts = scene.sensor->renderer().parts();
    for (std::size_t i = 0; i < cut.size(); ++i)
      cut[i] = parts[i] == BodyPart::None ? 0 : f.millimetres[i];
    DepthFrameView v = f;
    v.millimetres = cut;
    ASSERT_TRUE(seg.segment(v, std::nullopt));
    EXPECT_FALSE(seg.floorFound());
    double recall = 0, precision = 0;
    overlap(seg, scene.sensor->renderer(), recall, precision);
    EXPECT_GT(recall, 0.9);
    EXPECT_GT(precision, 0.99);
  }
}

// A line of dropped readings across the waist (as the sensor drops the edges of a forearm held
// across it) cuts the body's region in two: both halves are the person, with the room in view and
// with the background removed.
TEST(TrackingSegmentation, ABodyCutAcrossByDroppedReadingsIsOnePerson) {
  for (const bool backgroundRemoved : {false, true}) {
    Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.7f, 1.0f}), sensorAt(0));
    Segmenter seg;
    seg.configure(kinectV1Intrinsics(), {});
    std::vector<std::uint16_t> cut(640 * 480);
    for (std::uint64_t k = 0; k < 20; ++k) {
      const DepthFrameView f = scene.frame(k);
      const auto parts = scene.sensor->renderer().parts();
      for (std::size_t i = 0; i < cut.size(); ++i) {
        const bool body = parts[i] != BodyPart::None;
        cut[i] = backgroundRemoved && !body ? 0 : f.millimetres[i];
        // Rows 262-263 (one grid row), from frame 15 on: the cut comes after the background is
        // learned, as a forearm's would.
        const std::size_t row = i / 640;
        if (k >= 15 && body && (row == 262 || row == 263)) cut[i] = 0;
      }
      DepthFrameView v = f;
      v.millimetres = cut;
      ASSERT_TRUE(seg.segment(v, std::nullopt)) << "frame " << k;
      if (k < 15) continue;
      double recall = 0, precision = 0;
      overlap(seg, scene.sensor->renderer(), recall, precision);
      EXPECT_GT(recall, 0.85) << "frame " << k << (backgroundRemoved ? ", background removed" : "");
      EXPECT_GT(precision, 0.97) << "frame " << k;
      EXPECT_GT(seg.person().maxUp - seg.person().minUp, 1.5f) << "head to feet: one region";
    }
  }
}

// Arms held out to the sides with the forearms up (the "goal post"): the sensor has no depth for a
// few pixels where the upper arm meets the shoulder's side, which cut both arms off the body.
// Before regions were joined across such gaps, none of the arms' pixels was the person's.
TEST(TrackingSegmentation, ArmsCutOffByMissingDepthStayThePersons) {
  Scene scene(std::make_shared<PoseOverTime>(goalPost, BodyShape{1.58f, 0.88f}), sensorAt(0));
  Segmenter seg;
  seg.configure(kinectV1Intrinsics(), {});
  for (std::uint64_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(seg.segment(scene.frame(k), std::nullopt)) << "frame " << k;
    const DepthRenderer& r = scene.sensor->renderer();
    const int s = seg.stride();
    std::size_t arm = 0, hit = 0;
    for (int gy = 0; gy < seg.gridHeight(); ++gy) {
      for (int gx = 0; gx < seg.gridWidth(); ++gx) {
        const auto px = static_cast<std::size_t>(gy * s * r.intrinsics().width + gx * s);
        const BodyPart b = r.parts()[px];
        const bool isArm = b >= BodyPart::UpperArmLeft && b <= BodyPart::HandRight;
        if (!isArm || r.millimetres()[px] == 0) continue;
        ++arm;
        hit += seg.isPerson(gy * seg.gridWidth() + gx);
      }
    }
    ASSERT_GT(arm, 100u);
    EXPECT_GT(static_cast<double>(hit) / static_cast<double>(arm), 0.9) << "frame " << k;
  }
}

}  // namespace
}  // namespace tandem::tracking
