#include "font_atlas.hpp"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <string_view>

namespace tandem::display {
namespace {

constexpr int kPadding = 2;  // empty pixels around each glyph so linear filtering never bleeds
// The countdown's size carries only what the countdown and the message marks show.
constexpr std::string_view kHugeSet = "0123456789!?iGO";

struct FtLibrary {
  FT_Library lib = nullptr;
  ~FtLibrary() {
    if (lib) FT_Done_FreeType(lib);
  }
};
struct FtFace {
  FT_Face face = nullptr;
  ~FtFace() {
    if (face) FT_Done_Face(face);
  }
};

struct Pending {
  std::size_t size;
  std::uint32_t codepoint;
  int w, h, x = 0, y = 0;
  std::vector<std::uint8_t> bitmap;
};

bool wanted(std::size_t size, std::uint32_t cp) {
  if (static_cast<TextSize>(size) != TextSize::Huge) return cp < 127 || cp >= 160;
  return cp == ' ' || kHugeSet.find(static_cast<char>(cp)) != std::string_view::npos;
}

}  // namespace

std::array<int, kTextSizeCount> textPixelSizes(float h) {
  // Fractions of the frame height; at 720 lines: 29, 40, 54, 76 and 245 px. Body text is ~5.5%
  // of the screen's height: readable from 3 m on a 32-inch screen.
  return {static_cast<int>(std::lround(h * 0.040f)), static_cast<int>(std::lround(h * 0.056f)),
          static_cast<int>(std::lround(h * 0.075f)), static_cast<int>(std::lround(h * 0.105f)),
          static_cast<int>(std::lround(h * 0.34f))};
}

Result<FontAtlas> FontAtlas::build(const std::string& regular, const std::string& bold,
                                   const std::array<int, kTextSizeCount>& pixelSizes,
                                   int maxTextureSide) {
  const int atlasWidth = std::min(kMaxWidth, maxTextureSide);
  if (atlasWidth < 64) {
    return fail(ErrorCode::Unsupported, "GL_MAX_TEXTURE_SIZE " + std::to_string(maxTextureSide) +
                                            " is too small for the glyph atlas");
  }
  FtLibrary ft;
  if (FT_Init_FreeType(&ft.lib) != 0) return fail(ErrorCode::Io, "FreeType cannot start");
  FtFace faces[2];
  const std::string* paths[2] = {&regular, &bold};
  for (int f = 0; f < 2; ++f) {
    if (FT_New_Face(ft.lib, paths[f]->c_str(), 0, &faces[f].face) != 0) {
      return fail(ErrorCode::NotFound,
                  "cannot load the font " + *paths[f] + " (Debian package fonts-dejavu-core)");
    }
  }

  FontAtlas atlas;
  std::vector<Pending> pending;
  for (std::size_t s = 0; s < kTextSizeCount; ++s) {
    FT_Face face = faces[s < 2 ? 0 : 1].face;
    if (FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixelSizes[s])) != 0) {
      return fail(ErrorCode::Io,
                  "FreeType cannot size the font to " + std::to_string(pixelSizes[s]) + " px");
    }
    atlas.metrics_[s] = {static_cast<float>(face->size->metrics.ascender) / 64.0f,
                         static_cast<float>(face->size->metrics.height) / 64.0f};
    for (std::uint32_t cp = kFirstCodepoint; cp <= kLastCodepoint; ++cp) {
      if (!wanted(s, cp)) continue;
      const FT_UInt index = FT_Get_Char_Index(face, cp);
      if (index == 0 || FT_Load_Glyph(face, index, FT_LOAD_RENDER) != 0) continue;
      const FT_GlyphSlot g = face->glyph;
      Glyph& out = atlas.glyphs_[s][cp - kFirstCodepoint];
      out.present = true;
      out.advance = static_cast<float>(g->advance.x) / 64.0f;
      out.left = static_cast<float>(g->bitmap_left);
      out.top = static_cast<float>(g->bitmap_top);
      out.width = static_cast<float>(g->bitmap.width);
      out.height = static_cast<float>(g->bitmap.rows);
      Pending p{s, cp, static_cast<int>(g->bitmap.width), static_cast<int>(g->bitmap.rows), 0,
                0, {}};
      p.bitmap.resize(static_cast<std::size_t>(p.w) * static_cast<std::size_t>(p.h));
      for (int row = 0; row < p.h; ++row) {
        std::memcpy(p.bitmap.data() + static_cast<std::size_t>(row * p.w),
                    g->bitmap.buffer + static_cast<std::ptrdiff_t>(row) * g->bitmap.pitch,
                    static_cast<std::size_t>(p.w));
      }
      pending.push_back(std::move(p));
    }
  }

  // Shelf packing, tallest first.
  std::vector<Pending*> order;
  for (auto& p : pending) order.push_back(&p);
  std::ranges::sort(order, [](const Pending* a, const Pending* b) { return a->h > b->h; });
  int x = kPadding, y = kPadding, shelf = 0;
  for (Pending* p : order) {
    if (x + p->w + kPadding > atlasWidth) {
      x = kPadding;
      y += shelf + kPadding;
      shelf = 0;
    }
    p->x = x;
    p->y = y;
    x += p->w + kPadding;
    shelf = std::max(shelf, p->h);
  }
  // The exact height the shelves need (no power of two: see the header).
  const int height = y + shelf + kPadding;
  if (height > maxTextureSide) {
    return fail(ErrorCode::Unsupported, "the glyph atlas needs " + std::to_string(atlasWidth) +
                                            "x" + std::to_string(height) +
                                            " pixels, beyond this GPU's GL_MAX_TEXTURE_SIZE " +
                                            std::to_string(maxTextureSide));
  }
  atlas.width_ = atlasWidth;
  atlas.height_ = height;
  atlas.pixels_.assign(static_cast<std::size_t>(atlasWidth) * static_cast<std::size_t>(height), 0);
  for (const Pending& p : pending) {
    for (int row = 0; row < p.h; ++row) {
      std::memcpy(atlas.pixels_.data() + static_cast<std::size_t>((p.y + row) * atlasWidth + p.x),
                  p.bitmap.data() + static_cast<std::size_t>(row * p.w),
                  static_cast<std::size_t>(p.w));
    }
    Glyph& g = atlas.glyphs_[p.size][p.codepoint - kFirstCodepoint];
    const auto aw = static_cast<float>(atlasWidth);
    const auto ah = static_cast<float>(height);
    g.u0 = static_cast<float>(p.x) / aw;
    g.v0 = static_cast<float>(p.y) / ah;
    g.u1 = static_cast<float>(p.x + p.w) / aw;
    g.v1 = static_cast<float>(p.y + p.h) / ah;
  }
  return atlas;
}

const Glyph& FontAtlas::glyph(TextSize size, std::uint32_t codepoint) const noexcept {
  static const Glyph kNone{};
  const auto& table = glyphs_[static_cast<std::size_t>(size)];
  if (codepoint >= kFirstCodepoint && codepoint <= kLastCodepoint) {
    const Glyph& g = table[codepoint - kFirstCodepoint];
    if (g.present) return g;
  }
  const Glyph& q = table['?' - kFirstCodepoint];
  return q.present ? q : kNone;
}

std::uint32_t nextCodepoint(std::string_view text, std::size_t& i) noexcept {
  const auto b0 = static_cast<unsigned char>(text[i++]);
  if (b0 < 0x80) return b0;
  int extra = 0;
  std::uint32_t cp = 0;
  if ((b0 & 0xe0) == 0xc0) {
    extra = 1;
    cp = b0 & 0x1fu;
  } else if ((b0 & 0xf0) == 0xe0) {
    extra = 2;
    cp = b0 & 0x0fu;
  } else if ((b0 & 0xf8) == 0xf0) {
    extra = 3;
    cp = b0 & 0x07u;
  } else
    return 0xfffd;
  for (int k = 0; k < extra; ++k) {
    if (i >= text.size() || (static_cast<unsigned char>(text[i]) & 0xc0) != 0x80) return 0xfffd;
    cp = (cp << 6) | (static_cast<unsigned char>(text[i++]) & 0x3fu);
  }
  return cp;
}

}  // namespace tandem::display
