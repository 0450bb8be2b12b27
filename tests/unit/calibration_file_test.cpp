// The stored calibration (SPEC §5): exact round trip, damage refused with its reason, and the
// rules for reuse: same sensors, same ports, not moved.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/calibration_file.hpp"
#include "io/sha256.hpp"

namespace tandem {
namespace {

StoredCalibration sample() {
  StoredCalibration c;
  c.createdUnixSeconds = 1765771234;
  c.sensors = {{"A00366A08819045A", "1-1.2", Vec3(0.12f, -9.79f, 0.41f)},
               {"B00367B09920156B", "2-1", std::nullopt}};
  Calibration& k = c.calibration;
  k.sensorCount = 2;
  k.sensorToMain[1].rotation =
      Eigen::AngleAxisf(0.7f, Vec3(0.1f, 1, 0).normalized()).toRotationMatrix();
  k.sensorToMain[1].translation = Vec3(1.52f, 0.03f, 0.88f);
  k.residualMm = {0, 17.25f};
  k.pairs = {0, 412};
  for (std::size_t j = 1; j < kJointCount; ++j)
    k.limbLengths[j] = 0.05f + 0.013f * static_cast<float>(j);
  k.bodyFrame.rotation = Eigen::AngleAxisf(-0.2f, Vec3::UnitY()).toRotationMatrix();
  k.bodyFrame.origin = Vec3(0.01f, -0.1f, 2.4f);
  return c;
}

std::string reason(const std::string& text) {
  auto r = decodeCalibration(text, io::sha256Hex);
  return r ? "(decoded)" : r.error().message;
}

std::string resealed(std::string t) {
  const std::size_t at = t.find("sha256: ");
  t.replace(at + 8, 64, io::sha256Hex(std::string_view(t).substr(0, at)));
  return t;
}

std::string replaced(std::string s, std::string_view from, std::string_view to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

TEST(CalibrationFile, RoundTripsExactly) {
  const StoredCalibration c = sample();
  const std::string text = encodeCalibration(c, io::sha256Hex);
  auto back = decodeCalibration(text, io::sha256Hex);
  ASSERT_TRUE(back) << back.error().message << "\n" << text;
  EXPECT_EQ(back->createdUnixSeconds, c.createdUnixSeconds);
  EXPECT_EQ(back->sensors, c.sensors);
  EXPECT_EQ(back->calibration.sensorCount, 2u);
  EXPECT_EQ(back->calibration.sensorToMain[1].rotation, c.calibration.sensorToMain[1].rotation);
  EXPECT_EQ(back->calibration.sensorToMain[1].translation,
            c.calibration.sensorToMain[1].translation);
  EXPECT_EQ(back->calibration.residualMm[1], 17.25f);
  EXPECT_EQ(back->calibration.pairs[1], 412u);
  EXPECT_EQ(back->calibration.limbLengths, c.calibration.limbLengths);
  EXPECT_EQ(back->calibration.bodyFrame.rotation, c.calibration.bodyFrame.rotation);
  EXPECT_EQ(back->calibration.bodyFrame.origin, c.calibration.bodyFrame.origin);
  EXPECT_EQ(encodeCalibration(*back, io::sha256Hex), text);
  EXPECT_NE(text.find("\nsensor: 1 serial=B00367B09920156B port=2-1 gravity=none\n"),
            std::string::npos);
}

TEST(CalibrationFile, RefusesDamageWithItsReason) {
  const std::string t = encodeCalibration(sample(), io::sha256Hex);
  EXPECT_EQ(reason(""),
            "not a calibration file of this firmware (it does not start with "
            "'tandem-calibration 1')");
  EXPECT_EQ(reason(replaced(t, "pairs=412", "pairs=413")),
            "checksum mismatch: the file is damaged or was changed after it was written");
  EXPECT_EQ(reason(t.substr(0, t.size() - 1)), "the file ends before 'sha256:'");
  EXPECT_EQ(reason(t + "more\n"), "text after the sha256 line");
  EXPECT_EQ(reason(resealed(replaced(t, "sensors: 2", "sensors: 9"))),
            "line 3: sensors must be 1 to 8");
  EXPECT_EQ(reason(resealed(replaced(t, "t=1.52,", "t=nan,"))),
            "line 7: t: needs 3 finite numbers");
  EXPECT_EQ(reason(resealed(replaced(t, "t=1.52,", "t=15.2,"))), "line 7: t: beyond 10 m");
  EXPECT_EQ(reason(resealed(replaced(t, "r=1,0,0,0,1,0,0,0,1", "r=2,0,0,0,1,0,0,0,1"))),
            "line 6: not a rotation (not orthonormal with determinant 1)");
  EXPECT_EQ(reason(resealed(replaced(t, "r=1,0,0,0,1,0,0,0,1", "r=-1,0,0,0,1,0,0,0,1"))),
            "line 6: not a rotation (not orthonormal with determinant 1)");  // a reflection
  EXPECT_EQ(reason(resealed(replaced(t, "residual-mm=17.25", "residual-mm=-1"))),
            "line 7: residual-mm=... (0 to 1000) expected");
  EXPECT_EQ(reason(resealed(replaced(t, "limbs: 0 ", "limbs: 0 9 "))),
            "line 8: limbs must be 20 finite lengths");
  EXPECT_EQ(reason(resealed(replaced(t, "limbs: 0 ", "limbs: 2 "))),
            "line 8: a limb length outside 0 to 0.8 m");
  EXPECT_EQ(reason(resealed(replaced(t, "sensor: 1 ", "sensor: 0 "))),
            "line 5: sensor 1 expected here");
  EXPECT_EQ(reason(resealed(replaced(t, "port=2-1", "port=2\x01"))), "line 5: port=... expected");
  EXPECT_EQ(reason(resealed(replaced(t, "created: ", "made: "))), "line 2: expected 'created:'");
}

TEST(CalibrationFile, ReusedOnlyForTheSameSensorsOnTheSamePortsUnmoved) {
  const StoredCalibration c = sample();
  std::vector<SensorIdentity> now = c.sensors;
  EXPECT_TRUE(stillValid(c, now));
  // Settling noise: half a degree.
  now[0].gravity = Eigen::AngleAxisf(0.5f * 3.14159f / 180, Vec3::UnitX()) * *c.sensors[0].gravity;
  EXPECT_TRUE(stillValid(c, now));

  auto refusal = [&](std::vector<SensorIdentity> n) {
    auto r = stillValid(c, n);
    EXPECT_FALSE(r);
    if (r) return std::string();
    EXPECT_EQ(r.error().code, ErrorCode::Refused);
    return r.error().message;
  };
  auto moved = c.sensors;
  moved[0].gravity =
      Eigen::AngleAxisf(2.0f * 3.14159f / 180, Vec3::UnitX()) * *c.sensors[0].gravity;
  EXPECT_EQ(refusal(moved), "sensor 1 was moved (tilted by 2.0 degrees, more than 1.5)");
  auto other = c.sensors;
  other[1].serial = "C000";
  EXPECT_EQ(refusal(other), "sensor 2 is another one (serial C000, was B00367B09920156B)");
  auto replugged = c.sensors;
  replugged[0].port = "1-1.3";
  EXPECT_EQ(refusal(replugged), "sensor 1 was replugged into another port (1-1.3, was 1-1.2)");
  EXPECT_EQ(refusal({c.sensors[0]}), "calibrated for 2 sensors, 1 attached");
  // No reading now (accelerometer not answering): the tilt is not checked, the rest is.
  auto unknown = c.sensors;
  unknown[0].gravity.reset();
  EXPECT_TRUE(stillValid(c, unknown));
}

}  // namespace
}  // namespace tandem
