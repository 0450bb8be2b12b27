// The glyph atlas at its exact size (display/src/font_atlas.hpp): at 1080p it fits the 2048 x 2048
// texture limit of many embedded GPUs, a limit it cannot fit is refused clearly, and its CPU copy
// can be let go after the upload. FreeType only: no GL context needed.

#include <gtest/gtest.h>

#include "font_atlas.hpp"

namespace tandem::display {
namespace {

const std::string kRegular = std::string(TANDEM_FONT_DIR) + "/DejaVuSans.ttf";
const std::string kBold = std::string(TANDEM_FONT_DIR) + "/DejaVuSans-Bold.ttf";

TEST(FontAtlas, At1080pFitsA2048Texture) {
  auto atlas = FontAtlas::build(kRegular, kBold, textPixelSizes(1080), 2048);
  ASSERT_TRUE(atlas) << atlas.error().message;
  EXPECT_LE(atlas->width(), 2048);
  EXPECT_LE(atlas->height(), 2048);
  EXPECT_EQ(atlas->pixels().size(),
            static_cast<std::size_t>(atlas->width()) * static_cast<std::size_t>(atlas->height()));
  RecordProperty("atlas_1080p",
                 std::to_string(atlas->width()) + "x" + std::to_string(atlas->height()));
  std::printf("atlas at 1080p: %dx%d (%zu KiB)\n", atlas->width(), atlas->height(),
              atlas->pixels().size() / 1024);
  // Every glyph's box lies inside the image.
  for (std::size_t s = 0; s < kTextSizeCount; ++s) {
    const Glyph& g = atlas->glyph(static_cast<TextSize>(s), '8');
    ASSERT_TRUE(g.present);
    EXPECT_GE(g.u0, 0.0f);
    EXPECT_LE(g.u1, 1.0f);
    EXPECT_GE(g.v0, 0.0f);
    EXPECT_LE(g.v1, 1.0f);
  }
}

TEST(FontAtlas, IsAsTallAsItsShelvesNotAPowerOfTwo) {
  auto atlas = FontAtlas::build(kRegular, kBold, textPixelSizes(720), 2048);
  ASSERT_TRUE(atlas) << atlas.error().message;
  // The tallest glyph's bottom edge lies within the padding of the last row.
  float lowest = 0;
  for (std::size_t s = 0; s < kTextSizeCount; ++s) {
    for (std::uint32_t cp = kFirstCodepoint; cp <= kLastCodepoint; ++cp) {
      const Glyph& g = atlas->glyph(static_cast<TextSize>(s), cp);
      if (g.present) lowest = std::max(lowest, g.v1 * static_cast<float>(atlas->height()));
    }
  }
  EXPECT_GE(lowest + 2.0f + 0.5f, static_cast<float>(atlas->height()));
}

TEST(FontAtlas, TooSmallATextureLimitIsAClearError) {
  auto atlas = FontAtlas::build(kRegular, kBold, textPixelSizes(2160), 1024);
  ASSERT_FALSE(atlas);
  EXPECT_EQ(atlas.error().code, ErrorCode::Unsupported);
  EXPECT_NE(atlas.error().message.find("GL_MAX_TEXTURE_SIZE 1024"), std::string::npos)
      << atlas.error().message;
}

TEST(FontAtlas, ReleasesItsPixelsAndKeepsItsGlyphs) {
  auto atlas = FontAtlas::build(kRegular, kBold, textPixelSizes(360), 2048);
  ASSERT_TRUE(atlas) << atlas.error().message;
  const Glyph before = atlas->glyph(TextSize::Body, 'A');
  atlas->releasePixels();
  EXPECT_EQ(atlas->pixels().capacity(), 0u);
  EXPECT_EQ(atlas->glyph(TextSize::Body, 'A').u0, before.u0);
  EXPECT_GT(atlas->width(), 0);
}

}  // namespace
}  // namespace tandem::display
