#pragma once
// The glyph atlas (made once, at start): every glyph the screens draw, at each text size, rendered
// by FreeType into one 8-bit alpha image. Huge (the countdown) holds only digits and a few marks.
// The image is as tall as its shelves need, not rounded up to a power of two: GLES2 allows any
// size for a texture sampled with CLAMP_TO_EDGE and without mipmaps, which is how the renderer
// samples it. Both sides must fit the GPU's GL_MAX_TEXTURE_SIZE (2048 on many embedded GPUs).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "display/renderer.hpp"

namespace tandem::display {

struct Glyph {
  float u0 = 0, v0 = 0, u1 = 0, v1 = 0;  // in the atlas, [0, 1]
  float width = 0, height = 0;           // bitmap, pixels
  float left = 0, top = 0;               // bearing from the pen position (top: up from baseline)
  float advance = 0;                     // pixels
  bool present = false;
};

inline constexpr std::uint32_t kFirstCodepoint = 32;
inline constexpr std::uint32_t kLastCodepoint = 255;  // Latin-1
inline constexpr std::size_t kGlyphSlots = kLastCodepoint - kFirstCodepoint + 1;

struct FontMetrics {
  float ascender = 0;
  float lineHeight = 0;
};

class FontAtlas {
 public:
  // The atlas width: the widest texture every GLES2 GPU of the box's class takes.
  static constexpr int kMaxWidth = 2048;

  // pixelSizes: the em size of each TextSize. Regular for Small and Body, bold for the rest.
  // maxTextureSide: GL_MAX_TEXTURE_SIZE; an atlas that would not fit is refused (Unsupported,
  // saying how tall it would be).
  static Result<FontAtlas> build(const std::string& regular, const std::string& bold,
                                 const std::array<int, kTextSizeCount>& pixelSizes,
                                 int maxTextureSide = kMaxWidth);

  // A present glyph for any code point: '?' stands in for missing ones.
  const Glyph& glyph(TextSize size, std::uint32_t codepoint) const noexcept;
  const FontMetrics& metrics(TextSize size) const noexcept {
    return metrics_[static_cast<std::size_t>(size)];
  }
  int width() const { return width_; }
  int height() const { return height_; }
  // The image, until releasePixels(): after the upload only the GPU's copy is kept.
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }
  void releasePixels() { std::vector<std::uint8_t>().swap(pixels_); }

 private:
  std::array<std::array<Glyph, kGlyphSlots>, kTextSizeCount> glyphs_{};
  std::array<FontMetrics, kTextSizeCount> metrics_{};
  std::vector<std::uint8_t> pixels_;
  int width_ = 0;
  int height_ = 0;
};

// The em size of each TextSize for a frame `frameHeight` pixels tall (see Renderer::create).
std::array<int, kTextSizeCount> textPixelSizes(float frameHeight);

// Decodes one UTF-8 code point at text[i] and advances i; malformed bytes give U+FFFD.
std::uint32_t nextCodepoint(std::string_view text, std::size_t& i) noexcept;

}  // namespace tandem::display
