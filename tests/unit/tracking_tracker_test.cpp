// Body tracking (core/tracking/body_tracker.hpp) on the virtual Kinect: the calibration pose is
// tracked; the person leaving gives NotTracked and coming back is found again; a hidden arm is
// reported Inferred; no left/right swap through a 60 degree turn; the same input gives the same
// output; no allocation per frame; an arm behind the torso is Inferred and in front Tracked; a
// partial frame holds the last pose; the hands keep their tracks through a fresh placement; without
// a floor the stature of a person whole in view is measured; feet on the floor are placed and
// Tracked; a hip behind the raised thigh and hands above the view are not Tracked; a bent arm is
// not learned as a short one; arms cut off by missing depth are found; a recovered arm must agree
// better with the depth.

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "tracking_scene.hpp"

namespace tandem::tracking {
namespace {

using namespace test;

double visibleMeanError(const Skeleton& s, const FrameTruth& t, std::size_t& n) {
  double e = 0;
  n = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (!t.visible[j]) continue;
    e += static_cast<double>((s.position[j] - t.sensor[j]).norm());
    ++n;
  }
  return n ? e / static_cast<double>(n) : 0;
}

TEST(BodyTracker, TracksTheCalibrationPose) {
  for (const BodyShape shape : {BodyShape{1.55f, 0.85f}, BodyShape{1.93f, 1.25f}}) {
    Scene scene(std::make_shared<PoseOverTime>(standing, shape), sensorAt(0));
    BodyTracker tracker = makeTracker();
    for (std::uint64_t k = 0; k < 30; ++k) {
      const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
      if (k < 20) continue;
      std::size_t n = 0;
      EXPECT_LT(visibleMeanError(s, scene.sensor->truth(), n), 0.06) << "stature " << shape.stature;
      EXPECT_GT(n, 15u);
      for (std::size_t j = 0; j < kJointCount; ++j) {
        if (s.state[j] == TrackingState::Tracked) {
          EXPECT_LT((s.position[j] - scene.sensor->truth().sensor[j]).norm(), 0.10f)
              << jointName(j);
        }
      }
    }
    EXPECT_NEAR(tracker.model().stature, shape.stature, 0.06f);
  }
}

// A person standing still (the virtual Kinect's depth noise on a motionless body): each joint's
// RMS distance from its mean over two seconds stays under 1 cm on the torso and 2 cm on the
// wrists and hands (the smoothing's job, joint_smoother.hpp); without smoothing it is larger.
TEST(BodyTracker, AStillPersonsJointsDoNotJitter) {
  auto jitter = [](bool smoothing, double& torso, double& hands) {
    Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.70f, 1.0f}), sensorAt(0));
    TrackerConfig c;
    c.intrinsics = kinectV1Intrinsics();
    c.smoothing.enabled = smoothing;
    BodyTracker tracker = std::move(*BodyTracker::create(c));
    std::vector<Skeleton> frames;
    for (std::uint64_t k = 0; k < 90; ++k) {
      const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
      if (k >= 30) frames.push_back(s);
    }
    const std::array<Joint, 7> torsoJoints = {
        Joint::HipCenter,     Joint::Spine,   Joint::ShoulderCenter, Joint::ShoulderLeft,
        Joint::ShoulderRight, Joint::HipLeft, Joint::HipRight};
    const std::array<Joint, 4> handJoints = {Joint::WristLeft, Joint::HandLeft, Joint::WristRight,
                                             Joint::HandRight};
    auto rms = [&](auto joints) {
      double sum = 0;
      std::size_t n = 0;
      for (const Joint j : joints) {
        Vec3 mean = Vec3::Zero();
        for (const Skeleton& f : frames) mean += f.position[index(j)];
        mean /= static_cast<float>(frames.size());
        for (const Skeleton& f : frames) {
          sum += static_cast<double>((f.position[index(j)] - mean).squaredNorm());
          ++n;
        }
      }
      return std::sqrt(sum / static_cast<double>(n));
    };
    torso = rms(torsoJoints);
    hands = rms(handJoints);
  };
  double torso = 0, hands = 0, rawTorso = 0, rawHands = 0;
  jitter(true, torso, hands);
  jitter(false, rawTorso, rawHands);
  EXPECT_LT(torso, 0.01);
  EXPECT_LT(hands, 0.02);
  EXPECT_LT(torso + hands, rawTorso + rawHands);
}

// The hands are held as tracks (hand_track.hpp) through a fresh placement of the person already
// tracked: the fit lost every frame (no share of unexplained points is small enough), each frame
// starts from a new pose, and the hands stay as steady as where the fit goes on (started afresh
// with each new pose they were 2.5 times as noisy).
TEST(BodyTracker, HandsKeepTheirTracksThroughAFreshPlacement) {
  auto handNoise = [](bool lostEveryFrame) {
    Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.70f, 1.0f}), sensorAt(0));
    TrackerConfig c;
    c.intrinsics = kinectV1Intrinsics();
    if (lostEveryFrame) c.lostFraction = -1.0f;
    BodyTracker tracker = std::move(*BodyTracker::create(c));
    std::vector<Skeleton> frames;
    std::uint64_t placements = 0;
    for (std::uint64_t k = 0; k < 90; ++k) {
      frames.push_back(tracker.track(scene.frame(k), scene.sensor->gravity()));
      placements += tracker.diagnostics().reinitialised;
    }
    if (lostEveryFrame) {
      EXPECT_EQ(placements, 90u);
    }
    // Frame-to-frame noise: each frame's deviation from the midpoint of its neighbours.
    double sum = 0;
    std::size_t n = 0;
    for (const Joint j : {Joint::WristLeft, Joint::HandLeft, Joint::WristRight, Joint::HandRight}) {
      for (std::size_t k = 31; k + 1 < frames.size(); ++k) {
        const Vec3 mid =
            0.5f * (frames[k - 1].position[index(j)] + frames[k + 1].position[index(j)]);
        sum += static_cast<double>((frames[k].position[index(j)] - mid).squaredNorm());
        ++n;
      }
    }
    return std::sqrt(sum / static_cast<double>(n));
  };
  const double tracked = handNoise(false), replaced = handNoise(true);
  EXPECT_LT(replaced, 1.25 * tracked);
}

TEST(BodyTracker, NobodyIsNotTrackedAndAReturningPersonIsFoundAgain) {
  Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.75f, 1.0f}), sensorAt(0));
  EmptyRoom empty(sensorAt(0));
  BodyTracker tracker = makeTracker();
  auto allState = [](const Skeleton& s, TrackingState st) {
    for (auto x : s.state)
      if (x != st) return false;
    return true;
  };
  auto trackedNear = [&](const Skeleton& s) {
    std::size_t good = 0;
    for (std::size_t j = 0; j < kJointCount; ++j)
      good += s.state[j] == TrackingState::Tracked &&
              (s.position[j] - scene.sensor->truth().sensor[j]).norm() < 0.1f;
    return good;
  };
  for (std::uint64_t k = 0; k < 15; ++k) tracker.track(empty.frame(k), std::nullopt);
  EXPECT_TRUE(allState(tracker.skeleton(), TrackingState::NotTracked));
  for (std::uint64_t k = 15; k < 30; ++k) tracker.track(scene.frame(k), std::nullopt);
  EXPECT_GE(trackedNear(tracker.skeleton()), 15u);
  for (std::uint64_t k = 30; k < 45; ++k) {
    tracker.track(empty.frame(k), std::nullopt);
    EXPECT_TRUE(allState(tracker.skeleton(), TrackingState::NotTracked)) << "frame " << k;
    EXPECT_FALSE(tracker.diagnostics().personFound);
  }
  for (std::uint64_t k = 45; k < 60; ++k) tracker.track(scene.frame(k), std::nullopt);
  EXPECT_GE(trackedNear(tracker.skeleton()), 15u);
}

// The right arm behind the back, the sensor to the person's front-left: the right hand and wrist
// are hidden by the body.
PoseParams armBehind(double) {
  PoseParams p;
  p.armR.flex = -40;
  p.armR.abd = 5;
  p.armR.elbow = 100;
  p.armR.twist = 80;
  return p;
}

TEST(BodyTracker, HiddenArmIsInferred) {
  Scene scene(std::make_shared<PoseOverTime>(armBehind, BodyShape{1.75f, 1.0f}), sensorAt(40));
  BodyTracker tracker = makeTracker();
  std::size_t hidden = 0, hiddenTracked = 0;
  for (std::uint64_t k = 0; k < 40; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 10) continue;
    for (std::size_t j :
         {index(Joint::WristRight), index(Joint::HandRight), index(Joint::ElbowRight)}) {
      if (scene.sensor->truth().visible[j]) continue;
      ++hidden;
      hiddenTracked += s.state[j] == TrackingState::Tracked;
    }
  }
  ASSERT_GE(hidden, 25u) << "the scene should hide the right hand";
  EXPECT_LE(static_cast<double>(hiddenTracked), 0.05 * static_cast<double>(hidden));
}

// Standing with the arms a little out, turning to the left by 60 degrees and back.
PoseParams turning(double t) {
  PoseParams p;
  p.armL.abd = p.armR.abd = 25;
  p.armL.elbow = p.armR.elbow = 30;
  const double phase = std::min(1.0, std::max(0.0, (t - 0.5) / 3.0));  // 0.5 s still, 3 s there
  const double back = std::min(1.0, std::max(0.0, (t - 4.0) / 3.0));
  p.yaw = static_cast<float>(60.0 * (std::sin(phase * 1.5707963) - std::sin(back * 1.5707963)));
  return p;
}

TEST(BodyTracker, NoLeftRightSwapThroughASixtyDegreeTurn) {
  for (float yaw : {0.0f, 30.0f}) {  // from facing the sensor to 60 degrees; from -30 to +30
    Scene scene(std::make_shared<PoseOverTime>(turning, BodyShape{1.7f, 1.0f}), sensorAt(yaw));
    BodyTracker tracker = makeTracker();
    std::size_t frames = 0, swapped = 0;
    for (std::uint64_t k = 0; k < 7 * 30; k += 2) {  // 15 Hz: twice the motion per frame
      const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
      const auto& t = scene.sensor->truth().sensor;
      for (auto [l, r] : {std::pair{Joint::HandLeft, Joint::HandRight},
                          std::pair{Joint::ElbowLeft, Joint::ElbowRight},
                          std::pair{Joint::KneeLeft, Joint::KneeRight},
                          std::pair{Joint::ShoulderLeft, Joint::ShoulderRight}}) {
        const Vec3& pl = s.position[index(l)];
        const Vec3& pr = s.position[index(r)];
        const float straight = (pl - t[index(l)]).norm() + (pr - t[index(r)]).norm();
        const float crossed = (pl - t[index(r)]).norm() + (pr - t[index(l)]).norm();
        ++frames;
        swapped += crossed < straight;
      }
    }
    EXPECT_EQ(swapped, 0u) << "of " << frames << " joint pairs, sensor at " << yaw;
  }
}

TEST(BodyTracker, SameInputSameOutput) {
  Scene scene(std::make_shared<PoseOverTime>(turning, BodyShape{1.8f, 1.1f}), sensorAt(10));
  std::vector<std::vector<std::uint16_t>> frames;
  for (std::uint64_t k = 0; k < 40; ++k) {
    const DepthFrameView f = scene.frame(k * 3);
    frames.emplace_back(f.millimetres.begin(), f.millimetres.end());
  }
  BodyTracker a = makeTracker(), b = makeTracker();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const DepthFrameView v{frames[k], kinectV1Intrinsics(), static_cast<std::int64_t>(k),
                           static_cast<std::uint32_t>(k)};
    const Skeleton sa = a.track(v, std::nullopt);
    const Skeleton sb = b.track(v, std::nullopt);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      EXPECT_EQ(sa.position[j], sb.position[j]);
      EXPECT_EQ(sa.state[j], sb.state[j]);
    }
  }
  // And after reset() the same again.
  a.reset();
  b.reset();
  for (std::size_t k = 0; k < 5; ++k) {
    const DepthFrameView v{frames[k], kinectV1Intrinsics(), 0, 0};
    EXPECT_EQ(a.track(v, std::nullopt).position, b.track(v, std::nullopt).position);
  }
}

TEST(BodyTracker, NoAllocationPerFrame) {
  if (!tandem::test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is unavailable under AddressSanitizer";
  Scene scene(std::make_shared<PoseOverTime>(turning, BodyShape{1.7f, 1.0f}), sensorAt(0));
  EmptyRoom empty(sensorAt(0));
  BodyTracker tracker = makeTracker();
  std::vector<std::vector<std::uint16_t>> frames;
  for (std::uint64_t k = 0; k < 30; ++k) {
    const DepthFrameView f = k >= 12 && k < 16 ? empty.frame(k) : scene.frame(k * 4);
    frames.emplace_back(f.millimetres.begin(), f.millimetres.end());
  }
  const auto gravity = scene.sensor->gravity();
  tandem::test::AllocationCounter counter;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const DepthFrameView v{frames[k], kinectV1Intrinsics(), 0, 0};
    tracker.track(
        v, k % 2 ? gravity : std::nullopt);  // first sight, loss, return, with and without gravity
  }
  EXPECT_EQ(counter.count(), 0u);
}

// Depth whose background was removed (the pixels that do not show the person read 0) has no
// floor: the stature is then measured from the whole person in view, head to soles, instead of
// guessed; a person cut off at the hips keeps the typical adult's.
TEST(BodyTracker, MeasuresTheStatureWithoutAFloorWhenThePersonIsWholeInView) {
  for (const BodyShape shape : {BodyShape{1.55f, 0.85f}, BodyShape{1.93f, 1.25f}}) {
    Scene scene(std::make_shared<PoseOverTime>(standing, shape), sensorAt(0));
    BodyTracker tracker = makeTracker();
    std::vector<std::uint16_t> person;
    for (std::uint64_t k = 0; k < 5; ++k) {
      const DepthFrameView f = scene.frame(k);
      const auto parts = scene.sensor->renderer().parts();
      person.assign(f.millimetres.begin(), f.millimetres.end());
      for (std::size_t c = 0; c < person.size(); ++c)
        if (parts[c] == BodyPart::None) person[c] = 0;
      tracker.track({person, f.intrinsics, f.timestampUs, f.sequence}, scene.sensor->gravity());
    }
    EXPECT_NEAR(tracker.model().stature, shape.stature, 0.06f) << "stature " << shape.stature;
  }
  // Rows below 260 blank: the tall person ends at the hips, about a metre below the head.
  Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.93f, 1.25f}), sensorAt(0));
  BodyTracker tracker = makeTracker();
  std::vector<std::uint16_t> cut;
  for (std::uint64_t k = 0; k < 5; ++k) {
    const DepthFrameView f = scene.frame(k);
    const auto parts = scene.sensor->renderer().parts();
    cut.assign(f.millimetres.begin(), f.millimetres.end());
    const std::size_t width = static_cast<std::size_t>(f.intrinsics.width);
    for (std::size_t c = 0; c < cut.size(); ++c)
      if (parts[c] == BodyPart::None || c / width >= 260) cut[c] = 0;
    tracker.track({cut, f.intrinsics, f.timestampUs, f.sequence}, scene.sensor->gravity());
  }
  EXPECT_NEAR(tracker.model().stature, 1.70f, 0.001f);
}

// A person first seen partly (seated, crouching; here the rows under the hips blank) keeps the
// typical adult's stature; seen rising, their span grows a few centimetres a frame, and they are
// measured once it holds still, not on the way up (the legs stayed short once standing).
TEST(BodyTracker, ARisingPersonIsMeasuredOnceStanding) {
  const float stature = 1.93f;
  Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{stature, 1.25f}), sensorAt(0));
  BodyTracker tracker = makeTracker();
  std::vector<std::uint16_t> shown;
  for (std::uint64_t k = 0; k < 60; ++k) {
    // Cut at row 260 (the hips) for 20 frames, then 8 rows lower each frame (4.3 cm of the
    // person 3.1 m away, a rise at 1.3 m/s), then whole.
    const std::size_t cutRow = 260 + 8 * static_cast<std::size_t>(k < 20 ? 0 : k - 20);
    const DepthFrameView f = scene.frame(k);
    const auto parts = scene.sensor->renderer().parts();
    shown.assign(f.millimetres.begin(), f.millimetres.end());
    const std::size_t width = static_cast<std::size_t>(f.intrinsics.width);
    for (std::size_t c = 0; c < shown.size(); ++c)
      if (parts[c] == BodyPart::None || c / width >= cutRow) shown[c] = 0;
    tracker.track({shown, f.intrinsics, f.timestampUs, f.sequence}, scene.sensor->gravity());
    if (k == 19) {
      EXPECT_NEAR(tracker.model().stature, 1.70f, 0.001f) << "measured while cut";
    }
  }
  EXPECT_NEAR(tracker.model().stature, stature, 0.06f);
}

TEST(BodyTracker, OtherImageSizes) {
  // 320x240 frames (every other pixel of the 640x480 render) with their own intrinsics.
  Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.7f, 1.0f}), sensorAt(0));
  Intrinsics half = kinectV1Intrinsics();
  half.width = 320;
  half.height = 240;
  half.fx /= 2;
  half.fy /= 2;
  half.cx = (half.cx - 0.5f) / 2;
  half.cy = (half.cy - 0.5f) / 2;
  BodyTracker tracker = makeTracker(half);
  std::vector<std::uint16_t> small(320 * 240);
  for (std::uint64_t k = 0; k < 25; ++k) {
    const DepthFrameView f = scene.frame(k);
    for (int y = 0; y < 240; ++y)
      for (int x = 0; x < 320; ++x)
        small[static_cast<std::size_t>(y * 320 + x)] =
            f.millimetres[static_cast<std::size_t>(2 * y * 640 + 2 * x)];
    const Skeleton& s = tracker.track({small, half, 0, 0}, std::nullopt);
    if (k < 15) continue;
    std::size_t n = 0;
    EXPECT_LT(visibleMeanError(s, scene.sensor->truth(), n), 0.07);
  }
  TrackerConfig tiny;
  tiny.intrinsics = Intrinsics{10, 10, 5, 5, 5, 5};
  EXPECT_FALSE(BodyTracker::create(tiny).has_value());
}

// The calibration pose with the arms a little away from the body.
PoseParams calibrationPose(double) {
  PoseParams p;
  p.armL.abd = p.armR.abd = 15;
  return p;
}

// Arms longer and shorter than the average proportions: the tracker measures them in the first
// two seconds instead of assuming them, and the wrists and hands follow (closer than with the
// proportional arms). The measured length runs a few percent short: the fingertips' extent is
// measured against Winter's whole hand (0.108 H), longer than the virtual body's.
TEST(BodyTracker, LearnsTheArmLengthOfThePersonInView) {
  for (const float armScale : {0.88f, 1.15f}) {
    BodyShape shape{1.75f, 1.0f};
    shape.armScale = armScale;
    Scene scene(std::make_shared<PoseOverTime>(calibrationPose, shape), sensorAt(10));
    BodyTracker learning = makeTracker();
    TrackerConfig fixedConfig;
    fixedConfig.intrinsics = kinectV1Intrinsics();
    fixedConfig.learnArmFrames = 0;  // proportional arms
    fixedConfig.joints = JointDefinition::Model;
    BodyTracker fixed = std::move(*BodyTracker::create(fixedConfig));
    double learnedError = 0, fixedError = 0;
    std::size_t n = 0;
    for (std::uint64_t k = 0; k < 75; ++k) {
      const Skeleton& a = learning.track(scene.frame(k), scene.sensor->gravity());
      const Skeleton& b = fixed.track(scene.frame(k), scene.sensor->gravity());
      if (k < 65) continue;
      for (std::size_t j : {index(Joint::WristLeft), index(Joint::HandLeft),
                            index(Joint::WristRight), index(Joint::HandRight)}) {
        const Vec3& t = scene.sensor->truth().sensor[j];
        learnedError += static_cast<double>((a.position[j] - t).norm());
        fixedError += static_cast<double>((b.position[j] - t).norm());
        ++n;
      }
    }
    learnedError /= static_cast<double>(n);
    fixedError /= static_cast<double>(n);
    EXPECT_NEAR(learning.diagnostics().armScale, armScale, 0.07f);
    EXPECT_FLOAT_EQ(fixed.diagnostics().armScale, 1.0f);
    EXPECT_LT(learnedError, 0.06) << "arm scale " << armScale;
    EXPECT_LT(learnedError, fixedError) << "arm scale " << armScale;
  }
}

// The right forearm held across the body, behind the back or in front of the belly, the sensor
// 30 degrees to the person's right: the same arm is hidden by the torso in one and in plain view
// in the other.
PoseParams forearmAcross(bool behind) {
  PoseParams p;
  p.armR.flex = behind ? -20 : 35;
  p.armR.abd = 10;
  p.armR.elbow = behind ? 100 : 95;
  p.armR.twist = behind ? -85 : 85;
  return p;
}
PoseParams forearmBehind(double) {
  return forearmAcross(true);
}
PoseParams forearmInFront(double) {
  return forearmAcross(false);
}

// A joint is Tracked only where the sensor sees its body part: the fitted model is drawn as the
// sensor would see it, and the measured depth must show the joint's part there, not the torso in
// front of it. (Judged by the fit's own assignment of points to parts instead, the hidden hand
// placed on the back's surface was reported Tracked in 15 of these 40 joint-frames.)
TEST(BodyTracker, AnArmBehindTheTorsoIsInferredAndInFrontIsTracked) {
  const std::array<std::size_t, 2> forearm = {index(Joint::WristRight), index(Joint::HandRight)};
  for (const bool behind : {true, false}) {
    Scene scene(std::make_shared<PoseOverTime>(behind ? forearmBehind : forearmInFront,
                                               BodyShape{1.6f, 1.0f}),
                sensorAt(-30));
    BodyTracker tracker = makeTracker();
    std::size_t hidden = 0, hiddenTracked = 0, visible = 0, visibleTracked = 0, trackedFar = 0;
    for (std::uint64_t k = 0; k < 30; ++k) {
      const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
      if (k < 10) continue;
      for (std::size_t j : forearm) {
        const bool tracked = s.state[j] == TrackingState::Tracked;
        if (scene.sensor->truth().visible[j]) {
          ++visible;
          visibleTracked += tracked;
        } else {
          ++hidden;
          hiddenTracked += tracked;
        }
        trackedFar += tracked && (s.position[j] - scene.sensor->truth().sensor[j]).norm() > 0.1f;
      }
    }
    if (behind) {
      ASSERT_EQ(hidden, 40u) << "the torso should hide the right wrist and hand";
      EXPECT_LE(hiddenTracked, 2u);
    } else {
      ASSERT_EQ(visible, 40u) << "the right wrist and hand should be in view";
      EXPECT_GE(visibleTracked, 32u);
      EXPECT_EQ(trackedFar, 0u);
    }
  }
}

// A frame in which the segmentation keeps only part of the person (here the depth above the hips
// is lost) does not drag the torso onto what remains: the last pose is held, reported Inferred,
// and the next whole frames are tracked as before.
TEST(BodyTracker, APartialFrameHoldsTheLastPose) {
  Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.75f, 1.0f}), sensorAt(0));
  BodyTracker tracker = makeTracker();
  for (std::uint64_t k = 0; k < 20; ++k) tracker.track(scene.frame(k), scene.sensor->gravity());
  const Skeleton before = tracker.skeleton();
  const DepthFrameView whole = scene.frame(20);
  std::vector<std::uint16_t> cut(whole.millimetres.begin(), whole.millimetres.end());
  const float hipV = scene.sensor->truth().v[index(Joint::HipCenter)];
  for (std::size_t i = 0; i < static_cast<std::size_t>(hipV) * 640; ++i) cut[i] = 0;
  const Skeleton& held =
      tracker.track({cut, whole.intrinsics, whole.timestampUs, 20}, scene.sensor->gravity());
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(held.state[j], TrackingState::Inferred) << jointName(j);
    EXPECT_EQ(held.position[j], before.position[j]) << jointName(j);
  }
  std::size_t n = 0;
  for (std::uint64_t k = 21; k < 25; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    EXPECT_LT(visibleMeanError(s, scene.sensor->truth(), n), 0.06);
  }
  std::size_t tracked = 0;
  for (auto st : tracker.skeleton().state) tracked += st == TrackingState::Tracked;
  EXPECT_GE(tracked, 15u);
}

// Feet, the hips behind a raised thigh, and hands above the view (the foot part and the states'
// cover and view-edge rules, body_tracker.hpp step 4).

TEST(BodyTracker, FeetOnTheFloorArePlacedAndTrackedWhereSeen) {
  // Standing on the floor the feet's cells lie within the floor margin; the segmentation keeps
  // them and the foot part is fitted to them.
  Scene scene(std::make_shared<PoseOverTime>(standing, BodyShape{1.75f, 1.0f}), sensorAt(20));
  BodyTracker tracker = makeTracker();
  std::size_t seen = 0, tracked = 0;
  double error = 0;
  for (std::uint64_t k = 0; k < 30; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 10) continue;
    for (std::size_t j : {index(Joint::FootLeft), index(Joint::FootRight)}) {
      if (!scene.sensor->truth().visible[j]) continue;
      ++seen;
      tracked += s.state[j] == TrackingState::Tracked;
      error += static_cast<double>((s.position[j] - scene.sensor->truth().sensor[j]).norm());
    }
  }
  ASSERT_GE(seen, 30u) << "both feet should be in view";
  EXPECT_GE(static_cast<double>(tracked), 0.8 * static_cast<double>(seen));
  EXPECT_LT(error / static_cast<double>(seen), 0.05);
}

// Marching's high knee: the left thigh raised towards the sensor, in front of the left hip.
PoseParams kneeUp(double) {
  PoseParams p;
  p.legL.lift = 0.45f;
  p.legL.fwd = 0.15f;
  return p;
}

TEST(BodyTracker, AHipBehindTheRaisedThighIsInferred) {
  Scene scene(std::make_shared<PoseOverTime>(kneeUp, BodyShape{1.75f, 1.0f}), sensorAt(0));
  BodyTracker tracker = makeTracker();
  std::size_t hidden = 0, hiddenTracked = 0;
  for (std::uint64_t k = 0; k < 30; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 10) continue;
    const std::size_t j = index(Joint::HipLeft);
    if (scene.sensor->truth().visible[j]) continue;
    ++hidden;
    hiddenTracked += s.state[j] == TrackingState::Tracked;
  }
  ASSERT_GE(hidden, 15u) << "the raised thigh should hide the left hip";
  // Before the cover rule: 14 of 20 hidden hip frames were Tracked (the thigh is the hip's part).
  EXPECT_LE(static_cast<double>(hiddenTracked), 0.1 * static_cast<double>(hidden));
}

// Both arms raised forwards and up, elbows bent, the sensor close enough that the forearms run out
// of the view's top.
PoseParams armsUp(double) {
  PoseParams p;
  p.armL.flex = p.armR.flex = 130;
  p.armL.abd = p.armR.abd = 30;
  p.armL.elbow = p.armR.elbow = 50;
  return p;
}

TEST(BodyTracker, HandsAboveTheViewAreNotTracked) {
  Placement near = sensorAt(0);
  near.position.z() = 1.9f;
  Scene scene(std::make_shared<PoseOverTime>(armsUp, BodyShape{1.80f, 1.0f}), near);
  BodyTracker tracker = makeTracker();
  std::size_t hidden = 0, hiddenTracked = 0;
  for (std::uint64_t k = 0; k < 30; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 10) continue;
    for (std::size_t j : {index(Joint::HandLeft), index(Joint::HandRight), index(Joint::WristLeft),
                          index(Joint::WristRight)}) {
      if (scene.sensor->truth().visible[j]) continue;
      ++hidden;
      hiddenTracked += s.state[j] == TrackingState::Tracked;
    }
  }
  ASSERT_GE(hidden, 30u) << "the hands should be above the view";
  // Before the edge rule: 32 of 80 hidden wrist and hand frames were Tracked, now 10 (a wrist
  // whose forearm the model ends inside the view can still pass).
  EXPECT_LE(static_cast<double>(hiddenTracked), 0.2 * static_cast<double>(hidden));
}

// Arms out to the sides, forearms up (the "goal post"), held through the arm-learning window: the
// arm's points lie close to the shoulder-to-centre line although the elbow is bent 95 degrees.
// Taken as straight arms, they gave the clamp's lower bound (0.75), and the hands then sat 15 cm
// short of the truth.
TEST(BodyTracker, ABentArmIsNotLearnedAsAShortStraightOne) {
  Scene scene(std::make_shared<PoseOverTime>(goalPost, BodyShape{1.76f, 1.04f}), sensorAt(0));
  BodyTracker tracker = makeTracker();
  double error = 0;
  std::size_t n = 0;
  for (std::uint64_t k = 0; k < 70; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 62) continue;
    for (std::size_t j : {index(Joint::WristLeft), index(Joint::HandLeft), index(Joint::WristRight),
                          index(Joint::HandRight)}) {
      error += static_cast<double>((s.position[j] - scene.sensor->truth().sensor[j]).norm());
      ++n;
    }
  }
  EXPECT_NEAR(tracker.diagnostics().armScale, 1.0f, 0.07f);
  EXPECT_LT(error / static_cast<double>(n), 0.06);
}

// The same goal post on a slim person: the sensor's missing pixels at the shoulders cut both arms
// off the body's surface. The segmentation joins them, and the geodesic search must step across
// the gap too, or the hands are no extrema and the forearms, once wrong, are never searched for
// there (they hung 30-55 cm off the raised hands for the whole clip).
TEST(BodyTracker, ArmsCutOffByMissingDepthAreFound) {
  Scene scene(std::make_shared<PoseOverTime>(goalPost, BodyShape{1.58f, 0.88f}), sensorAt(0));
  BodyTracker tracker = makeTracker();
  double error = 0;
  std::size_t n = 0;
  for (std::uint64_t k = 0; k < 30; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 10) continue;
    for (std::size_t j : {index(Joint::WristLeft), index(Joint::HandLeft), index(Joint::WristRight),
                          index(Joint::HandRight)}) {
      error += static_cast<double>((s.position[j] - scene.sensor->truth().sensor[j]).norm());
      ++n;
    }
  }
  EXPECT_LT(error / static_cast<double>(n), 0.06);
}

// Horse stance, fists chambered at the hips, the person turned 30 degrees to the left: the right
// upper arm is behind the torso (weakly seen), so the limb is searched for afresh, and a placement
// across the chest explained more points (the chest's, a few cm off the torso's model) than the
// true one. It was taken at 2.6 s and held for the rest of the clip (wrist 40-52 cm off from 4 s to
// 6.7 s). A new placement must now make the drawn body agree better with the depth.
TEST(BodyTracker, ARecoveredArmMustAgreeBetterWithTheDepth) {
  PersonVariation person = PersonVariation::fromSeed(23);
  person.shape.stature = 1.76f;
  person.shape.breadth = 1.04f;
  Scene scene(std::make_shared<Performance>(exerciseClip(Exercise::HorseStance, false), person),
              sensorAt(30), 23 * 131 + 1);
  BodyTracker tracker = makeTracker();
  double error = 0;
  std::size_t n = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    const Skeleton& s = tracker.track(scene.frame(k), scene.sensor->gravity());
    if (k < 120) continue;
    for (std::size_t j : {index(Joint::WristRight), index(Joint::HandRight)}) {
      if (!scene.sensor->truth().visible[j]) continue;
      error += static_cast<double>((s.position[j] - scene.sensor->truth().sensor[j]).norm());
      ++n;
    }
  }
  ASSERT_GT(n, 40u);
  EXPECT_LT(error / static_cast<double>(n), 0.08);
}

}  // namespace
}  // namespace tandem::tracking
