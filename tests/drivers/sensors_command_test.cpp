// `tandem sensors` end to end against the fake Kinect under umockdev-wrapper (label "usb"): the
// JSON report, the saved 16-bit PNG, and streaming through an unplug and replug.

#include <png.h>

#include <cstdio>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "fake_kinect.hpp"
#include "kinect/protocol.hpp"

namespace tandem::cli {
int runSensors(std::span<const std::string_view> args);
}

namespace tandem::kinect {
namespace {

using namespace std::chrono_literals;
using test::FakeKinect;

class SensorsCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    testbed_ = test::createTestbed();
    if (!test::inMockEnvironment()) {
      if (test::tierRequired("usb")) GTEST_FAIL() << "TANDEM_REQUIRE_TIERS names usb: no umockdev";
      GTEST_SKIP() << "not under umockdev-wrapper (libumockdev-preload not loaded)";
    }
  }
  void TearDown() override {
    fakes_.clear();
    test::destroyTestbed(testbed_);
  }
  int run(std::vector<std::string_view> args, std::string& out) {
    testing::internal::CaptureStdout();
    const int rc = cli::runSensors(args);
    out = testing::internal::GetCapturedStdout();
    return rc;
  }
  // The first `"name": N` in the JSON (the key followed by optional blanks and digits).
  static unsigned long long field(const std::string& json, const std::string& name) {
    const std::string key = "\"" + name + "\":";
    const auto at = json.find(key);
    if (at == std::string::npos) return ~0ull;
    std::size_t i = at + key.size();
    while (i < json.size() && json[i] == ' ') ++i;
    if (i >= json.size() || json[i] < '0' || json[i] > '9') return ~0ull;
    return std::stoull(json.substr(i));
  }

  UMockdevTestbed* testbed_ = nullptr;
  std::vector<std::unique_ptr<FakeKinect>> fakes_;
};

TEST_F(SensorsCommand, NoKinectSaysSoAndFails) {
  std::string out;
  EXPECT_EQ(run({"--json"}, out), 1);
  EXPECT_EQ(out, "{\"devices\":[]}\n");
}

TEST_F(SensorsCommand, StreamsReportsJsonAndSavesExactDepthPng) {
  fakes_.push_back(std::make_unique<FakeKinect>(testbed_, test::FakeKinectConfig{}));
  const auto png = std::filesystem::temp_directory_path() / "tandem-sensors-test.png";
  std::filesystem::remove(png);
  const std::string pngPath = png.string();
  std::string out;
  ASSERT_EQ(run({"--stream", "1.5", "--json", "--save-depth", pngPath}, out), 0) << out;
  EXPECT_NE(out.find("\"model\":\"Kinect v1 (1414)\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"serial\":\"A00366A08793039A\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"bus\":\"1-1.1\""), std::string::npos) << out;
  EXPECT_NE(out.find("\"accel\":[0.000,9.807,0.000]"), std::string::npos) << out;
  EXPECT_GE(field(out, "frames"), 10u) << out;  // ~45 at 30 fps; loose for loaded machines
  EXPECT_EQ(field(out, "packet_errors"), 0u) << out;
  EXPECT_EQ(field(out, "reconnects"), 0u) << out;

  // The PNG: 640x480, 16-bit grey, pixels equal to one of the fake's patterns in mm.
  std::FILE* f = std::fopen(pngPath.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  png_structp rd = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(rd);
  if (setjmp(png_jmpbuf(rd))) {
    FAIL() << "libpng could not read " << pngPath;
  }
  png_init_io(rd, f);
  png_read_info(rd, info);
  ASSERT_EQ(png_get_image_width(rd, info), 640u);
  ASSERT_EQ(png_get_image_height(rd, info), 480u);
  ASSERT_EQ(png_get_bit_depth(rd, info), 16);
  png_set_swap(rd);  // to host order (little-endian)
  std::vector<std::uint16_t> mm(kDepthPixels);
  for (int y = 0; y < 480; ++y) {
    png_read_row(rd, reinterpret_cast<png_bytep>(mm.data() + y * 640), nullptr);
  }
  png_destroy_read_struct(&rd, &info, nullptr);
  std::fclose(f);
  ZeroPlaneParams zp;
  zp.constShift = 205;  // the fake's
  const auto table = DepthTable::fromZeroPlane(zp);
  bool match = false;
  for (int n = 0; n < FakeKinect::kPatternFrames && !match; ++n) {
    match = true;
    for (std::size_t i = 0; i < kDepthPixels && match; ++i) {
      match = mm[i] == table[FakeKinect::patternRaw(i, n)];
    }
  }
  EXPECT_TRUE(match) << "saved depth is not one of the frames the device sent";
  std::filesystem::remove(png);
}

TEST_F(SensorsCommand, KeepsStreamingThroughUnplugAndReplug) {
  fakes_.push_back(std::make_unique<FakeKinect>(testbed_, test::FakeKinectConfig{}));
  auto& fake = *fakes_.back();
  std::thread plug([&] {
    // Unplug once the stream runs (slow sanitizer builds take a while to start it).
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (fake.framesSent() < 5 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(10ms);
    }
    fake.unplug();
    std::this_thread::sleep_for(700ms);
    fake.replug();
  });
  std::string out;
  const int rc = run({"--stream", "5", "--json"}, out);
  plug.join();
  EXPECT_EQ(rc, 0) << out;
  EXPECT_EQ(field(out, "reconnects"), 1u) << out;
  EXPECT_GE(field(out, "frames"), 20u) << out;  // before and after the gap (~80 at 30 fps)
}

}  // namespace
}  // namespace tandem::kinect
