// `tandem screens`: every screen to PNG off-screen, clear refusals of bad arguments, and a clear
// failure of --kms where there is no screen.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <span>
#include <string_view>
#include <vector>

#include "display/offscreen_backend.hpp"
#include "display/samples.hpp"
#include "tier_skip.hpp"

namespace tandem::cli {
int runScreens(std::span<const std::string_view> args);  // firmware/src/cli/cmd_screens.cpp
}

namespace {

namespace fs = std::filesystem;

int run(std::vector<std::string_view> args) { return tandem::cli::runScreens(args); }

TEST(ScreensCommand, WritesEveryScreenAsPng) {
  if (auto b = tandem::display::OffscreenBackend::create({64, 64}); !b) {
    TANDEM_SKIP_OR_FAIL("display", "no off-screen EGL here: " << b.error().message);
  }
  const fs::path dir = fs::temp_directory_path() / "tandem_screens_test";
  fs::remove_all(dir);
  const std::string out = dir.string();
  ASSERT_EQ(run({"--out", out, "--size", "320x180"}), 0);
  std::size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::ifstream in(e.path(), std::ios::binary);
    char sig[4] = {};
    in.read(sig, 4);
    EXPECT_EQ(std::string_view(sig + 1, 3), "PNG") << e.path();
    ++pngs;
  }
  // Every sample screen, and the session twice more (other expert style, other palette).
  EXPECT_EQ(pngs, tandem::display::sampleScreens().size() + 2);
  EXPECT_TRUE(fs::exists(dir / "06-session-ghost.png"));
  EXPECT_TRUE(fs::exists(dir / "06-session-colour-blind.png"));
  fs::remove_all(dir);
}

TEST(ScreensCommand, RefusesBadArguments) {
  EXPECT_EQ(run({}), 2);
  EXPECT_EQ(run({"--out", "/tmp/x", "--size", "12x3"}), 2);
  EXPECT_EQ(run({"--out", "/tmp/x", "--size", "wide"}), 2);
  EXPECT_EQ(run({"--out", "/tmp/x", "--palette", "pink"}), 2);
  EXPECT_EQ(run({"--out", "/tmp/x", "--expert", "above"}), 2);
  EXPECT_EQ(run({"--kms", "--seconds", "-1"}), 2);
}

TEST(ScreensCommand, KmsWithoutAScreenFails) {
  EXPECT_EQ(run({"--kms", "--device", "/dev/null"}), 1);
}

}  // namespace
