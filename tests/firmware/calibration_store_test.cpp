// The calibration store (SPEC §5, §12): kept in the state folder across a restart, written
// atomically, damaged files refused with the reason, invalid for other sensors.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "calibration/calibration_store.hpp"
#include "run_command.hpp"

namespace tandem::calibration {
namespace {

StoredCalibration sample() {
  StoredCalibration c;
  c.createdUnixSeconds = 1765771234;
  c.sensors = {{"A1", "1-1.2", Vec3(0, -9.8f, 0.2f)}, {"", "virtual:left45", std::nullopt}};
  c.calibration.sensorCount = 2;
  c.calibration.sensorToMain[1].translation = Vec3(1, 0, 1);
  c.calibration.residualMm[1] = 9;
  return c;
}

TEST(CalibrationStore, SurvivesARestartAndIsReusedForTheSameSensors) {
  const std::string state = test::scratchDir("calstore");
  {
    CalibrationStore store(state);
    EXPECT_EQ(store.load().error().code, ErrorCode::NotFound);
    ASSERT_TRUE(store.save(sample()));
  }
  CalibrationStore again(state);  // a new process would do the same
  EXPECT_EQ(again.path(), state + "/calibration/current.calibration");
  auto reused = again.reuse(sample().sensors);
  ASSERT_TRUE(reused) << reused.error().message;
  EXPECT_EQ(reused->sensorToMain[1].translation, Vec3(1, 0, 1));
  // No temporary file is left beside it.
  std::size_t files = 0;
  for (const auto& f : std::filesystem::directory_iterator(state + "/calibration")) {
    (void)f;
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

TEST(CalibrationStore, AnotherSensorOrPortIsNotReused) {
  const std::string state = test::scratchDir("calstore-other");
  CalibrationStore store(state);
  ASSERT_TRUE(store.save(sample()));
  auto now = sample().sensors;
  now[0].serial = "A2";
  auto r = store.reuse(now);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Refused);
  EXPECT_NE(r.error().message.find("sensor 1 is another one"), std::string::npos);
}

TEST(CalibrationStore, ADamagedFileIsRefusedWithItsPathAndReason) {
  const std::string state = test::scratchDir("calstore-damaged");
  CalibrationStore store(state);
  ASSERT_TRUE(store.save(sample()));
  {
    std::fstream f(store.path(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(40);
    f.put('9');
  }
  auto r = store.load();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::BadInput);
  EXPECT_EQ(r.error().message.find(store.path() + ": "), 0u) << r.error().message;
  // Saving anew replaces it.
  ASSERT_TRUE(store.save(sample()));
  EXPECT_TRUE(store.load());
}

TEST(CalibrationStore, AnUnwritableStateFolderIsAnError) {
  CalibrationStore store("/proc/tandem-no-such-state");
  auto r = store.save(sample());
  ASSERT_FALSE(r);
  EXPECT_FALSE(r.error().message.empty());
}

}  // namespace
}  // namespace tandem::calibration
