// The KMS backend without a screen: it must fail with a clear message, never crash or hang
// (SPEC §10). With a real screen attached the kiosk itself exercises it.

#include <gtest/gtest.h>

#include <filesystem>

#include "display/kms_backend.hpp"
#include "display/offscreen_backend.hpp"
#include "display/screen.hpp"
#include "tier_skip.hpp"

namespace tandem::display {
namespace {

bool anyDrmCard() {
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/dri", ec)) {
    if (e.path().filename().string().starts_with("card")) return true;
  }
  return false;
}

TEST(KmsBackend, FailsClearlyWithoutAnyDrmDevice) {
  if (anyDrmCard()) GTEST_SKIP() << "this machine has a DRM card; the no-device path is not reachable here";
  auto b = KmsBackend::create({});
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().code, ErrorCode::Unsupported);
  EXPECT_NE(b.error().message.find("/dev/dri"), std::string::npos) << b.error().message;
  EXPECT_NE(b.error().message.find("off-screen"), std::string::npos) << b.error().message;
}

TEST(KmsBackend, NamesAMissingDevice) {
  KmsConfig c;
  c.device = "/nonexistent/dri/card7";
  auto b = KmsBackend::create(c);
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().code, ErrorCode::NotFound);
  EXPECT_NE(b.error().message.find("/nonexistent/dri/card7"), std::string::npos) << b.error().message;
}

TEST(KmsBackend, RefusesADeviceThatIsNotKms) {
  KmsConfig c;
  c.device = "/dev/null";
  auto b = KmsBackend::create(c);
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().code, ErrorCode::Unsupported);
  EXPECT_NE(b.error().message.find("/dev/null is not a KMS device"), std::string::npos) << b.error().message;
}

TEST(OpenScreen, WithoutFallbackKeepsKmsError) {
  ScreenConfig c;
  c.kms.device = "/dev/null";
  auto s = openScreen(c);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::Unsupported);
}

TEST(OpenScreen, FallsBackOffscreenWhenConfiguredAndSaysWhy) {
  if (auto probe = OffscreenBackend::create({64, 64}); !probe) {
    TANDEM_SKIP_OR_FAIL("display", "no off-screen EGL here: " << probe.error().message);
  }
  ScreenConfig c;
  c.kms.device = "/dev/null";
  c.offscreenFallback = true;
  c.offscreenSize = {320, 180};
  auto s = openScreen(c);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(s->offscreen);
  EXPECT_EQ(s->backend->size(), (Size{320, 180}));
  EXPECT_NE(s->fallbackReason.find("/dev/null"), std::string::npos);
  EXPECT_TRUE(s->backend->beginFrame());
  EXPECT_TRUE(s->backend->present());
}

}  // namespace
}  // namespace tandem::display
