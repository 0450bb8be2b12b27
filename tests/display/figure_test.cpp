// A figure (display/figure.hpp) is the screens' background with what draw() laid on it, written as
// a PNG of the figure's size; a path it cannot write is an error that names it.

#include <gtest/gtest.h>
#include <png.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "display/figure.hpp"
#include "display/offscreen_backend.hpp"
#include "display/renderer.hpp"
#include "png_read.hpp"
#include "tier_skip.hpp"

namespace tandem::display {
namespace {

std::vector<std::uint8_t> readRgba(const std::string& path, Size& size) {
  test::PngPixels px;
  auto rgba = test::readPng<std::uint8_t>(path, PNG_FORMAT_RGBA, px);
  size = {px.width, px.height};
  return rgba;
}

TEST(Figure, IsTheBackgroundWithWhatWasDrawnAtItsSize) {
  const auto path = (std::filesystem::temp_directory_path() / "tandem-figure.png").string();
  constexpr Size kSize{160, 90};
  constexpr Rgba kMark = hex(0xe69f00);
  auto written = drawFigurePng(kSize, path, [&](Renderer& g) {
    g.roundedRect({100, 10, 40, 30}, 0, kMark);  // top right: x 100-140, y 10-40
  });
  if (!written)
    TANDEM_SKIP_OR_FAIL("display", "no off-screen EGL here: " << written.error().message);
  Size size{};
  const auto rgba = readRgba(path, size);
  ASSERT_FALSE(rgba.empty()) << "no PNG read back from " << path;
  EXPECT_EQ(size, kSize);
  const auto at = [&](int x, int y) {
    const std::size_t i = 4 * static_cast<std::size_t>(y * size.width + x);
    return std::array<int, 3>{rgba[i], rgba[i + 1], rgba[i + 2]};
  };
  const auto near = [](std::array<int, 3> px, Rgba c) {
    const auto channel = [](float v) { return static_cast<int>(v * 255.0f + 0.5f); };
    return std::abs(px[0] - channel(c.r)) <= 2 && std::abs(px[1] - channel(c.g)) <= 2 &&
           std::abs(px[2] - channel(c.b)) <= 2;
  };
  EXPECT_TRUE(near(at(120, 25), kMark)) << "the drawn mark, top row first";
  EXPECT_TRUE(near(at(20, 70), theme::kBackground)) << "the background elsewhere";
  std::filesystem::remove(path);
}

TEST(Figure, APathItCannotWriteIsNamed) {
  if (auto b = OffscreenBackend::create({32, 32}); !b)
    TANDEM_SKIP_OR_FAIL("display", "no off-screen EGL here: " << b.error().message);
  const std::string path = "/nonexistent-dir/figure.png";
  auto written = drawFigurePng({32, 32}, path, [](Renderer&) {});
  ASSERT_FALSE(written);
  EXPECT_NE(written.error().message.find(path), std::string::npos) << written.error().message;
}

}  // namespace
}  // namespace tandem::display
