#include "core/calibration.hpp"

#include <Eigen/Geometry>

#include <random>

#include <gtest/gtest.h>

#include "synthetic_person.hpp"

namespace tandem {
namespace {

using test::armRaise;
using test::PoseAngles;
using test::posePerson;

RigidTransform leftSensorPlacement() {
  // A sensor 45 degrees to the user's left, 1.9 m to the side, a little higher, tilted down.
  RigidTransform t;
  t.rotation = (Eigen::AngleAxisf(-0.785f, Vec3::UnitY()) * Eigen::AngleAxisf(0.12f, Vec3::UnitX()))
                   .toRotationMatrix();
  t.translation = Vec3(-1.9f, 0.25f, 0.6f);
  return t;
}

float rotationErrorDeg(const Mat3& a, const Mat3& b) {
  const Eigen::AngleAxisf d(a.transpose() * b);
  return d.angle() * 57.29578f;
}

// Standing frames with a little sway, as the main sensor and sensor k see them.
struct Window {
  std::vector<Skeleton> main, other;
};
Window standingWindow(const RigidTransform& kToMain, std::size_t frames, float noiseM,
                      unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> noise(0, noiseM);
  const RigidTransform mainToK = kToMain.inverse();
  Window w;
  for (std::size_t f = 0; f < frames; ++f) {
    PoseAngles a;
    a.leftArmRaise = a.rightArmRaise = 0.3f + 0.02f * std::sin(0.2f * float(f));
    Skeleton truth = posePerson(a, 1.72f, Vec3(0.02f * std::sin(0.1f * float(f)), 0, 2.4f));
    Skeleton m = truth, k = transformed(truth, mainToK);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      m.position[j] += Vec3(noise(rng), noise(rng), noise(rng));
      k.position[j] += Vec3(noise(rng), noise(rng), noise(rng));
    }
    w.main.push_back(m);
    w.other.push_back(k);
  }
  return w;
}

Calibrator calibratorFor(const Window& w) {
  Calibrator c(2, w.main.size());
  for (std::size_t f = 0; f < w.main.size(); ++f) {
    const Skeleton pair[2] = {w.main[f], w.other[f]};
    c.add(pair);
  }
  return c;
}

TEST(Kabsch, RecoversAKnownTransformExactly) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Vec3> a, b;
  const RigidTransform t = leftSensorPlacement();
  for (int k = 0; k < 20; ++k) {
    a.emplace_back(u(rng), u(rng), u(rng));
    b.push_back(t.apply(a.back()));
  }
  const RigidTransform est = kabsch(a, b);
  EXPECT_LT(rotationErrorDeg(est.rotation, t.rotation), 1e-3f);
  EXPECT_LT((est.translation - t.translation).norm(), 1e-5f);
}

TEST(Kabsch, CorrectsAReflectionToAProperRotation) {
  // Points mirrored through a plane: the best orthogonal map is a reflection (det -1); the rigid
  // fit must return a rotation instead.
  std::vector<Vec3> a = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
  std::vector<Vec3> b;
  for (const Vec3& p : a) b.emplace_back(-p.x(), p.y(), p.z());
  const RigidTransform est = kabsch(a, b);
  EXPECT_NEAR(est.rotation.determinant(), 1.0f, 1e-5f);
  EXPECT_NEAR((est.rotation * est.rotation.transpose() - Mat3::Identity()).norm(), 0.0f, 1e-5f);
}

// The case the reflection correction exists for, with a known answer: coplanar points (a person
// standing flat, the joints nearly in one plane). Their cross-covariance has rank 2, so the SVD's
// third pair of singular vectors has an arbitrary sign and U V^T can be the reflection through
// the plane; corrected, the fit must be exactly the rotation that moved them.
TEST(Kabsch, CoplanarPointsGiveTheKnownRotationNotItsReflection) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1, 1);
  const RigidTransform t = leftSensorPlacement();
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vec3> a, b;
    for (int k = 0; k < 12; ++k) {
      a.emplace_back(u(rng), u(rng), 0.0f);  // all in the plane z = 0
      b.push_back(t.apply(a.back()));
    }
    const RigidTransform est = kabsch(a, b);
    EXPECT_NEAR(est.rotation.determinant(), 1.0f, 1e-4f) << "trial " << trial;
    EXPECT_LT(rotationErrorDeg(est.rotation, t.rotation), 0.01f) << "trial " << trial;
    EXPECT_LT((est.translation - t.translation).norm(), 1e-4f) << "trial " << trial;
  }
}

TEST(Calibration, FindsTheSecondSensorsPlacementWithASmallResidual) {
  const RigidTransform truth = leftSensorPlacement();
  const Window w = standingWindow(truth, 60, 0.006f, 1);
  auto cal = calibratorFor(w).solve();
  ASSERT_TRUE(cal) << cal.error().message;
  EXPECT_LT(rotationErrorDeg(cal->sensorToMain[1].rotation, truth.rotation), 1.0f);
  EXPECT_LT((cal->sensorToMain[1].translation - truth.translation).norm(), 0.02f);
  // 6 mm per axis on each sensor: the residual is about sqrt(2) * sqrt(3) * 6 = 14.7 mm RMS.
  EXPECT_GT(cal->residualMm[1], 10.0f);
  EXPECT_LT(cal->residualMm[1], 20.0f);
  EXPECT_EQ(cal->pairs[1], 60u * kJointCount);
}

TEST(Calibration, AWrongJointDoesNotSpoilTheFit) {
  const RigidTransform truth = leftSensorPlacement();
  Window w = standingWindow(truth, 60, 0.004f, 2);
  // The side sensor snaps the right wrist onto the hip in every frame and still says Tracked.
  for (auto& s : w.other) s.position[index(Joint::WristRight)] = s[index(Joint::HipRight)];
  auto cal = calibratorFor(w).solve();
  ASSERT_TRUE(cal) << cal.error().message;
  EXPECT_LT(rotationErrorDeg(cal->sensorToMain[1].rotation, truth.rotation), 0.5f);
  EXPECT_LT((cal->sensorToMain[1].translation - truth.translation).norm(), 0.01f);
  EXPECT_LT(cal->residualMm[1], 10.0f);
  // A plain least-squares fit of the same pairs is measurably worse.
  std::vector<Vec3> from, to;
  for (std::size_t f = 0; f < w.main.size(); ++f) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      from.push_back(w.other[f][j]);
      to.push_back(w.main[f][j]);
    }
  }
  EXPECT_GT((kabsch(from, to).translation - truth.translation).norm(),
            2 * (cal->sensorToMain[1].translation - truth.translation).norm());
}

TEST(Calibration, LimbLengthsAndBodyFrameFromTheWindow) {
  const Window w = standingWindow(leftSensorPlacement(), 60, 0.003f, 4);
  auto cal = calibratorFor(w).solve();
  ASSERT_TRUE(cal) << cal.error().message;
  const float h = 1.72f;
  EXPECT_NEAR(cal->limbLengths[index(Joint::ElbowLeft)], 0.17f * h, 0.006f);
  EXPECT_NEAR(cal->limbLengths[index(Joint::KneeRight)], 0.24f * h, 0.006f);
  EXPECT_EQ(cal->limbLengths[0], 0.0f);
  // x along the hips (the person's right is the sensor's +x), y up.
  const Mat3& r = cal->bodyFrame.rotation;
  EXPECT_GT(r.row(0).dot(Vec3::UnitX()), 0.99f);
  EXPECT_GT(r.row(1).dot(Vec3::UnitY()), 0.99f);
  EXPECT_NEAR(r.determinant(), 1.0f, 1e-5f);
}

TEST(Calibration, GravityGivesUpWhenTheAccelerometerIsRead) {
  const Window w = standingWindow(leftSensorPlacement(), 30, 0.002f, 5);
  const Vec3 up = Vec3(0.0f, 0.97f, -0.24f).normalized();  // the main sensor is tilted
  auto cal = calibratorFor(w).solve({}, up);
  ASSERT_TRUE(cal) << cal.error().message;
  const Vec3 y = cal->bodyFrame.rotation.row(1).transpose();
  EXPECT_NEAR(y.dot(cal->bodyFrame.rotation.row(0).transpose()), 0.0f, 1e-5f);
  EXPECT_GT(y.dot(up), 0.99f);
}

TEST(Calibration, RefusesWhenASensorDoesNotSeeTheUser) {
  Window w = standingWindow(leftSensorPlacement(), 40, 0.003f, 6);
  for (auto& s : w.other) s.state.fill(TrackingState::NotTracked);
  auto cal = calibratorFor(w).solve();
  ASSERT_FALSE(cal);
  EXPECT_EQ(cal.error().code, ErrorCode::Refused);
  EXPECT_NE(cal.error().message.find("sensor 2 does not see the user"), std::string::npos)
      << cal.error().message;
}

TEST(Calibration, RefusesTooFewPairs) {
  Window w = standingWindow(leftSensorPlacement(), 20, 0.003f, 7);
  for (auto& s : w.other) {
    s.state.fill(TrackingState::Inferred);
    s.state[0] = TrackingState::Tracked;  // only the root is tracked by both: 20 pairs, one point
  }
  CalibrationOptions o;
  o.fit.minPairs = 40;
  auto cal = calibratorFor(w).solve(o);
  ASSERT_FALSE(cal);
  EXPECT_NE(cal.error().message.find("too few joint pairs"), std::string::npos)
      << cal.error().message;
}

TEST(Calibration, RefusesCollinearGeometry) {
  std::vector<Vec3> a, b;
  for (int k = 0; k < 30; ++k) {
    a.emplace_back(0.05f * float(k), 0.0f, 2.0f);  // all on one line
    b.push_back(leftSensorPlacement().apply(a.back()));
  }
  auto fit = fitRigidTransform(a, b);
  ASSERT_FALSE(fit);
  EXPECT_NE(fit.error().message.find("line"), std::string::npos);
}

TEST(Calibration, RefusesALooseFit) {
  // Sensor 2 sees a person who moves differently (someone else): nothing fits well.
  Window w = standingWindow(leftSensorPlacement(), 40, 0.003f, 8);
  std::mt19937 rng(9);
  std::normal_distribution<float> big(0, 0.15f);
  for (auto& s : w.other) {
    for (auto& p : s.position) p += Vec3(big(rng), big(rng), big(rng));
  }
  auto cal = calibratorFor(w).solve();
  ASSERT_FALSE(cal);
  EXPECT_EQ(cal.error().code, ErrorCode::Refused);
}

TEST(Calibration, OneSensorNeedsNoTransform) {
  const Window w = standingWindow(leftSensorPlacement(), 30, 0.003f, 10);
  Calibrator c(1, 30);
  for (const auto& s : w.main) c.add(std::span(&s, 1));
  auto cal = c.solve();
  ASSERT_TRUE(cal) << cal.error().message;
  EXPECT_EQ(cal->sensorCount, 1u);
  EXPECT_TRUE(cal->sensorToMain[0].rotation.isIdentity());
}

}  // namespace
}  // namespace tandem
