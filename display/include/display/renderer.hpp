#pragma once
// The GLES2 renderer (SPEC §7 colour, §10 screens). One shader program draws every primitive as an
// analytically anti-aliased quad (capsules for limbs and lines, discs for joints, rounded
// rectangles for panels and bars, glyphs from one FreeType atlas), in painter's order, in one
// vertex buffer: one draw call per frame.
//
// Fixed GPU memory (SPEC §1): the glyph atlas, the vertex buffer (maxQuads) and the index buffer
// are made once by create(); a frame that asks for more quads than the budget draws the first
// maxQuads and counts the rest. Drawing a frame allocates nothing.
//
// Budget (SPEC §11): the session screen at 1280x720 in well under a frame period (33 ms) on
// llvmpipe, the slowest renderer the box can fall back to. Measured by tests/bench/display_bench.cpp
// on the 2-core development machine, shared with other builds: median 8.4 to 10.6 ms a frame
// (glFinish included), about 0.3 ms of it on the calling thread; ~230 quads. The three-quarter
// view (floor, shadows, shaded tubes) draws ~285 quads: median 12.8 ms beside, 8.8 ms ghost, where
// the front view measured 15.3 and 11.2 ms on the same machine the same hour (less area filled).
// \context A current GLES2 context (a Backend) on the calling thread, for every method.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "core/colour_map.hpp"
#include "core/result.hpp"
#include "display/geometry.hpp"
#include "display/screens.hpp"

namespace tandem::display {

enum class ExpertStyle : std::uint8_t {
  Beside,  // the expert in a box of its own beside the user
  Ghost,   // the expert as a faint figure behind the user, at the same place and scale
};

// How skeletons are seen on the session screen (display/skeleton_view.hpp).
enum class SkeletonView : std::uint8_t {
  ThreeQuarter,  // in perspective from a three-quarter angle, with a floor and shading
  Front,         // straight from the front, flat (the body's x and y)
};

enum class TextSize : std::uint8_t { Small, Body, Heading, Title, Huge };
inline constexpr std::size_t kTextSizeCount = 5;

enum class Align : std::uint8_t { Left, Centre, Right };

struct RendererOptions {
  Palette palette = Palette::BlueToRed;
  ExpertStyle expertStyle = ExpertStyle::Beside;
  SkeletonView view = SkeletonView::ThreeQuarter;
  std::string regularFont;  // empty: DejaVuSans.ttf from TANDEM_FONT_DIR
  std::string boldFont;     // empty: DejaVuSans-Bold.ttf from TANDEM_FONT_DIR
  int maxQuads = 8192;      // vertex budget of one frame
  // The glyph atlas's largest side: 0 for the GPU's GL_MAX_TEXTURE_SIZE. Where the atlas for the
  // frame's text sizes does not fit, it is made for smaller sizes and drawn magnified.
  int maxAtlasSide = 0;
};

struct FrameStats {
  std::size_t quads = 0;    // drawn
  std::size_t dropped = 0;  // over the budget, not drawn
};

// The palette of the screens: dark background, white text, contrast well over 7:1.
namespace theme {
inline constexpr Rgba kBackground = hex(0x0b1426);
inline constexpr Rgba kPanel = hex(0x1b2a44);
inline constexpr Rgba kText = hex(0xffffff);
inline constexpr Rgba kTextDim = hex(0xc8d2e0);
inline constexpr Rgba kAccent = hex(0xffc400);
inline constexpr Rgba kOutline = hex(0xe6ecf5);
inline constexpr Rgba kExpert = hex(0xdde3ea);
}  // namespace theme

class Renderer {
 public:
  // Needs a current context (create the backend first). size: the frame size the text atlas is
  // made for; frames of another size are drawn scaled.
  static Result<std::unique_ptr<Renderer>> create(Size size, const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Draws one whole screen into the current frame of the given size: record() then end().
  void render(const Screen& screen, Size viewport) noexcept;
  // The CPU half of render(): lays the screen out into the vertex buffer without touching GL.
  // Allocates nothing (tests/display/alloc_test.cpp counts it).
  void record(const Screen& screen, Size viewport) noexcept;

  void setPalette(Palette palette) noexcept;
  void setExpertStyle(ExpertStyle style) noexcept;
  void setView(SkeletonView view) noexcept;
  const RendererOptions& options() const noexcept;

  // The primitives the screens are made of, public for tests and tools. A frame is
  // begin(), any number of primitives, end(); coordinates in pixels, y down. Only end() calls GL:
  // it clears the frame, uploads the vertices and draws them.
  void begin(Size viewport, Rgba clear) noexcept;
  void capsule(Point a, Point b, float radius, Rgba colour) noexcept;
  void disc(Point centre, float radius, Rgba colour) noexcept;
  // The same shaded as a tube (a ball) lit from the eye: the colour itself along the middle,
  // darker toward the edges (the session's skeletons in the three-quarter view).
  void tube(Point a, Point b, float radius, Rgba colour) noexcept;
  void ball(Point centre, float radius, Rgba colour) noexcept;
  void roundedRect(Rect r, float radius, Rgba colour) noexcept;
  // Draws text inside box, wrapped at spaces to the box's width, lines that do not fit the box's
  // height left out; returns the height used.
  float text(Rect box, std::string_view utf8, TextSize size, Rgba colour,
             Align align = Align::Left) noexcept;
  // Height text() would use in a box of this width (for centring it vertically).
  float textHeight(float boxWidth, std::string_view utf8, TextSize size) const noexcept;
  // Width of one line of text, unwrapped.
  float textWidth(std::string_view utf8, TextSize size) const noexcept;
  float lineHeight(TextSize size) const noexcept;
  void end() noexcept;

  FrameStats lastFrame() const noexcept;
  // Bytes of GPU memory held: atlas, vertex and index buffers (fixed from create()).
  std::size_t gpuBytes() const noexcept;
  // The glyph atlas texture's size (fixed from create()).
  Size atlasSize() const noexcept;

 private:
  Renderer();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::display
