#include "display/renderer.hpp"

#include <GLES2/gl2.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "font_atlas.hpp"

namespace tandem::display {

// Drawing of the screens themselves (screens.cpp), on the public primitives.
void drawScreen(Renderer& r, const Screen& screen, Size viewport) noexcept;

namespace {

// One vertex: position (px), colour, two shape parameters (see the fragment shader).
struct Vertex {
  float x, y;
  float r, g, b, a;
  float p0, p1, p2, p3;
  float radius, kind;
};
static_assert(sizeof(Vertex) == 12 * sizeof(float));

constexpr float kCapsule = 0, kRoundedRect = 1, kGlyph = 2, kTube = 3;

constexpr const char* kVertexShader = R"(
attribute vec2 aPos;
attribute vec4 aColour;
attribute vec4 aP0;
attribute vec2 aP1;
uniform vec2 uViewport;
varying vec2 vPos;
varying vec4 vColour;
varying vec4 vP0;
varying vec2 vP1;
void main() {
  vPos = aPos;
  vColour = aColour;
  vP0 = aP0;
  vP1 = aP1;
  gl_Position = vec4(aPos.x / uViewport.x * 2.0 - 1.0, 1.0 - aPos.y / uViewport.y * 2.0, 0.0, 1.0);
}
)";

// Coverage from signed distance (one pixel wide ramp): anti-aliased edges without MSAA.
// kind 0: capsule from vP0.xy to vP0.zw of radius vP1.x (a disc when both ends meet);
// kind 1: rectangle centred on vP0.xy with half size vP0.zw and corner radius vP1.x;
// kind 2: glyph, vP0.xy is the atlas coordinate;
// kind 3: capsule shaded as a tube seen from the eye: the colour itself over the middle 40% of
// the radius (so that the palette's colour reads exactly), falling to 55% of it at the rim like
// the cosine of a round surface's slope.
constexpr const char* kFragmentShader = R"(
#ifdef GL_FRAGMENT_PRECISION_HIGH
precision highp float;
#else
precision mediump float;
#endif
uniform sampler2D uAtlas;
varying vec2 vPos;
varying vec4 vColour;
varying vec4 vP0;
varying vec2 vP1;
void main() {
  float coverage;
  float shade = 1.0;
  if (vP1.y < 0.5 || vP1.y > 2.5) {
    vec2 pa = vPos - vP0.xy;
    vec2 ba = vP0.zw - vP0.xy;
    float h = clamp(dot(pa, ba) / max(dot(ba, ba), 1e-6), 0.0, 1.0);
    float d = length(pa - ba * h);
    coverage = clamp(0.5 - (d - vP1.x), 0.0, 1.0);
    if (vP1.y > 2.5) {
      float t = clamp((d / max(vP1.x, 1.0) - 0.4) / 0.6, 0.0, 1.0);
      shade = mix(0.55, 1.0, sqrt(1.0 - t * t));
    }
  } else if (vP1.y < 1.5) {
    vec2 q = abs(vPos - vP0.xy) - vP0.zw + vP1.x;
    float d = length(max(q, 0.0)) + min(max(q.x, q.y), 0.0) - vP1.x;
    coverage = clamp(0.5 - d, 0.0, 1.0);
  } else {
    coverage = texture2D(uAtlas, vP0.xy).a;
  }
  gl_FragColor = vec4(vColour.rgb * shade, vColour.a * coverage);
}
)";

Result<GLuint> compile(GLenum type, const char* source) {
  GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &source, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = {};
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    return fail(ErrorCode::Unsupported, std::string("GLES2 shader does not compile: ") + log);
  }
  return s;
}

std::string fontPath(const std::string& given, const char* file) {
  return given.empty() ? std::string(TANDEM_FONT_DIR) + "/" + file : given;
}

}  // namespace

struct Renderer::Impl {
  RendererOptions options;
  FontAtlas atlas;
  float atlasFrameHeight = 720;  // the frame height the atlas sizes were made for
  float textScale = 1;           // this frame's height over atlasFrameHeight
  Size viewport{};
  Rgba clear{};
  GLuint program = 0, vbo = 0, ibo = 0, texture = 0;
  GLint uViewport = -1, uAtlas = -1;
  GLint aPos = -1, aColour = -1, aP0 = -1, aP1 = -1;
  std::vector<Vertex> vertices;  // capacity maxQuads * 4, fixed at create()
  std::size_t maxQuads = 0;
  std::size_t dropped = 0;
  FrameStats last{};

  Vertex* quad() noexcept {
    if (vertices.size() + 4 > maxQuads * 4) {
      ++dropped;
      return nullptr;
    }
    vertices.resize(vertices.size() + 4);  // within the reserved capacity: no allocation
    return &vertices[vertices.size() - 4];
  }

  // A capsule's quad, of the given kind (kCapsule or kTube).
  void segment(Point a, Point b, float radius, Rgba colour, float kind) noexcept;
  template <class OnGlyph>
  float layout(Rect box, std::string_view text, TextSize size, Align align,
               OnGlyph&& onGlyph) const noexcept;
  float runWidth(std::string_view text, TextSize size) const noexcept {
    float w = 0;
    for (std::size_t i = 0; i < text.size();) w += atlas.glyph(size, nextCodepoint(text, i)).advance;
    return w * textScale;
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}

Renderer::~Renderer() {
  if (!impl_) return;
  if (impl_->program) glDeleteProgram(impl_->program);
  if (impl_->vbo) glDeleteBuffers(1, &impl_->vbo);
  if (impl_->ibo) glDeleteBuffers(1, &impl_->ibo);
  if (impl_->texture) glDeleteTextures(1, &impl_->texture);
}

Result<std::unique_ptr<Renderer>> Renderer::create(Size size, const RendererOptions& options) {
  if (size.width <= 0 || size.height <= 0) return fail(ErrorCode::InvalidArgument, "renderer size must be positive");
  // 16-bit indices reach 65536 vertices: 16384 quads.
  if (options.maxQuads < 256 || options.maxQuads > 16384) {
    return fail(ErrorCode::InvalidArgument, "maxQuads must be 256..16384");
  }
  std::unique_ptr<Renderer> r(new Renderer());
  Impl& m = *r->impl_;
  m.options = options;
  m.viewport = size;

  // The glyph atlas at this frame's text sizes, if it fits the GPU's largest texture; else at
  // the sizes of a smaller frame (each try 7/8 of the last, down to a third), drawn magnified by
  // textScale.
  GLint maxTexture = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxTexture);
  if (maxTexture <= 0) {
    return fail(ErrorCode::Unsupported, "no current GLES2 context (GL_MAX_TEXTURE_SIZE unknown)");
  }
  if (options.maxAtlasSide > 0) {
    maxTexture = std::min(maxTexture, static_cast<GLint>(options.maxAtlasSide));
  }
  float atlasHeight = static_cast<float>(size.height);
  Result<FontAtlas> atlas = fail(ErrorCode::Unsupported, "");
  for (int attempt = 0; attempt < 8; ++attempt, atlasHeight *= 0.875f) {
    atlas = FontAtlas::build(fontPath(options.regularFont, "DejaVuSans.ttf"),
                             fontPath(options.boldFont, "DejaVuSans-Bold.ttf"),
                             textPixelSizes(atlasHeight), maxTexture);
    if (atlas || atlas.error().code != ErrorCode::Unsupported) break;
  }
  if (!atlas) return std::unexpected(atlas.error());
  m.atlas = std::move(*atlas);
  m.atlasFrameHeight = atlasHeight;
  m.textScale = static_cast<float>(size.height) / atlasHeight;  // until begin() sets the frame's

  auto vs = compile(GL_VERTEX_SHADER, kVertexShader);
  if (!vs) return std::unexpected(vs.error());
  auto fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  if (!fs) {
    glDeleteShader(*vs);
    return std::unexpected(fs.error());
  }
  m.program = glCreateProgram();
  glAttachShader(m.program, *vs);
  glAttachShader(m.program, *fs);
  glLinkProgram(m.program);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint linked = 0;
  glGetProgramiv(m.program, GL_LINK_STATUS, &linked);
  if (!linked) return fail(ErrorCode::Unsupported, "GLES2 program does not link");
  m.uViewport = glGetUniformLocation(m.program, "uViewport");
  m.uAtlas = glGetUniformLocation(m.program, "uAtlas");
  m.aPos = glGetAttribLocation(m.program, "aPos");
  m.aColour = glGetAttribLocation(m.program, "aColour");
  m.aP0 = glGetAttribLocation(m.program, "aP0");
  m.aP1 = glGetAttribLocation(m.program, "aP1");

  // The fixed budget: buffers and atlas are made here, once.
  m.maxQuads = static_cast<std::size_t>(options.maxQuads);
  m.vertices.reserve(m.maxQuads * 4);
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.maxQuads * 4 * sizeof(Vertex)), nullptr,
               GL_DYNAMIC_DRAW);
  std::vector<GLushort> indices(m.maxQuads * 6);
  for (std::size_t q = 0; q < m.maxQuads; ++q) {
    const auto v = static_cast<GLushort>(q * 4);
    const GLushort six[6] = {v, static_cast<GLushort>(v + 1), static_cast<GLushort>(v + 2),
                             static_cast<GLushort>(v + 2), static_cast<GLushort>(v + 1),
                             static_cast<GLushort>(v + 3)};
    std::copy(six, six + 6, indices.begin() + static_cast<std::ptrdiff_t>(q * 6));
  }
  glGenBuffers(1, &m.ibo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(GLushort)),
               indices.data(), GL_STATIC_DRAW);

  glGenTextures(1, &m.texture);
  glBindTexture(GL_TEXTURE_2D, m.texture);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_ALPHA, m.atlas.width(), m.atlas.height(), 0, GL_ALPHA,
               GL_UNSIGNED_BYTE, m.atlas.pixels().data());
  m.atlas.releasePixels();  // the GPU holds it now
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
    return fail(ErrorCode::Unsupported, "GL error " + std::to_string(e) + " making the renderer's buffers");
  }
  return r;
}

void Renderer::render(const Screen& screen, Size viewport) noexcept {
  record(screen, viewport);
  end();
}

void Renderer::record(const Screen& screen, Size viewport) noexcept { drawScreen(*this, screen, viewport); }

void Renderer::setPalette(Palette palette) noexcept { impl_->options.palette = palette; }
void Renderer::setExpertStyle(ExpertStyle style) noexcept { impl_->options.expertStyle = style; }
void Renderer::setView(SkeletonView view) noexcept { impl_->options.view = view; }
const RendererOptions& Renderer::options() const noexcept { return impl_->options; }

void Renderer::begin(Size viewport, Rgba clear) noexcept {
  Impl& m = *impl_;
  m.viewport = viewport;
  m.textScale = static_cast<float>(viewport.height) / m.atlasFrameHeight;
  m.clear = clear;
  m.vertices.clear();
  m.dropped = 0;
}

void Renderer::capsule(Point a, Point b, float radius, Rgba c) noexcept {
  impl_->segment(a, b, radius, c, kCapsule);
}

void Renderer::tube(Point a, Point b, float radius, Rgba c) noexcept {
  impl_->segment(a, b, radius, c, kTube);
}

void Renderer::ball(Point centre, float radius, Rgba c) noexcept {
  impl_->segment(centre, centre, radius, c, kTube);
}

void Renderer::Impl::segment(Point a, Point b, float radius, Rgba c, float kind) noexcept {
  Vertex* v = quad();
  if (v == nullptr) return;
  // An oriented quad around the segment, one pixel wider than the shape for the edge ramp.
  float dx = b.x - a.x, dy = b.y - a.y;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (len > 1e-4f) {
    dx /= len;
    dy /= len;
  } else {
    dx = 1;
    dy = 0;
  }
  const float e = radius + 1.0f;
  const float nx = -dy * e, ny = dx * e;
  const float tx = dx * e, ty = dy * e;
  const Point corners[4] = {{a.x - tx + nx, a.y - ty + ny}, {a.x - tx - nx, a.y - ty - ny},
                            {b.x + tx + nx, b.y + ty + ny}, {b.x + tx - nx, b.y + ty - ny}};
  for (int k = 0; k < 4; ++k) {
    v[k] = {corners[k].x, corners[k].y, c.r, c.g, c.b, c.a, a.x, a.y, b.x, b.y, radius, kind};
  }
}

void Renderer::disc(Point centre, float radius, Rgba colour) noexcept {
  capsule(centre, centre, radius, colour);
}

void Renderer::roundedRect(Rect r, float radius, Rgba c) noexcept {
  if (r.w <= 0 || r.h <= 0) return;
  Vertex* v = impl_->quad();
  if (v == nullptr) return;
  radius = std::clamp(radius, 0.0f, std::min(r.w, r.h) / 2);
  const Point ctr = r.centre();
  const float x0 = r.x - 1, y0 = r.y - 1, x1 = r.x + r.w + 1, y1 = r.y + r.h + 1;
  const Point corners[4] = {{x0, y0}, {x0, y1}, {x1, y0}, {x1, y1}};
  for (int k = 0; k < 4; ++k) {
    v[k] = {corners[k].x, corners[k].y, c.r, c.g, c.b, c.a, ctr.x, ctr.y, r.w / 2, r.h / 2, radius, kRoundedRect};
  }
}

// Lays text out in lines wrapped at spaces (and at '\n') to box.w, calling onGlyph(glyph, x, y)
// with each glyph's pen position (baseline); returns the height used.
template <class OnGlyph>
float Renderer::Impl::layout(Rect box, std::string_view text, TextSize size, Align align,
                             OnGlyph&& onGlyph) const noexcept {
  const FontMetrics& fm = atlas.metrics(size);
  const float lineH = fm.lineHeight * textScale;
  const float ascender = fm.ascender * textScale;
  float y = 0;
  std::size_t start = 0;
  bool first = true;
  while (start <= text.size()) {
    // The longest run of whole words from start that fits the width (at least one word).
    std::size_t end = start, lineEnd = start;
    float width = 0;
    bool hardBreak = false;
    while (end < text.size()) {
      std::size_t wordEnd = end;
      while (wordEnd < text.size() && text[wordEnd] != ' ' && text[wordEnd] != '\n') ++wordEnd;
      const float w = runWidth(text.substr(start, wordEnd - start), size);
      if (w > box.w && lineEnd > start) break;
      width = w;
      lineEnd = wordEnd;
      end = wordEnd;
      if (end < text.size() && text[end] == '\n') {
        hardBreak = true;
        break;
      }
      if (end < text.size()) ++end;  // the space
    }
    if (!first && y + lineH > box.h) break;
    first = false;
    float x = box.x;
    if (align == Align::Centre) x = box.x + (box.w - width) / 2;
    if (align == Align::Right) x = box.x + box.w - width;
    const float baseline = box.y + y + ascender;
    const std::string_view line = text.substr(start, lineEnd - start);
    for (std::size_t i = 0; i < line.size();) {
      const Glyph& g = atlas.glyph(size, nextCodepoint(line, i));
      onGlyph(g, x, baseline);
      x += g.advance * textScale;
    }
    y += lineH;
    if (lineEnd >= text.size()) break;
    start = lineEnd + 1;  // past the space or the newline
    if (!hardBreak) {
      while (start < text.size() && text[start] == ' ') ++start;
    }
  }
  return y;
}

float Renderer::text(Rect box, std::string_view utf8, TextSize size, Rgba c, Align align) noexcept {
  Impl& m = *impl_;
  const float s = m.textScale;
  const bool pixelExact = std::abs(s - 1.0f) < 1e-3f;
  return m.layout(box, utf8, size, align, [&](const Glyph& g, float penX, float baseline) {
    if (g.width <= 0 || g.height <= 0) return;
    Vertex* v = m.quad();
    if (v == nullptr) return;
    float x0 = penX + g.left * s, y0 = baseline - g.top * s;
    if (pixelExact) {  // glyph texels on pixels: sharp text
      x0 = std::round(x0);
      y0 = std::round(y0);
    }
    const float x1 = x0 + g.width * s, y1 = y0 + g.height * s;
    v[0] = {x0, y0, c.r, c.g, c.b, c.a, g.u0, g.v0, 0, 0, 0, kGlyph};
    v[1] = {x0, y1, c.r, c.g, c.b, c.a, g.u0, g.v1, 0, 0, 0, kGlyph};
    v[2] = {x1, y0, c.r, c.g, c.b, c.a, g.u1, g.v0, 0, 0, 0, kGlyph};
    v[3] = {x1, y1, c.r, c.g, c.b, c.a, g.u1, g.v1, 0, 0, 0, kGlyph};
  });
}

float Renderer::textHeight(float boxWidth, std::string_view utf8, TextSize size) const noexcept {
  return impl_->layout({0, 0, boxWidth, 1e9f}, utf8, size, Align::Left,
                       [](const Glyph&, float, float) {});
}

float Renderer::textWidth(std::string_view utf8, TextSize size) const noexcept {
  return impl_->runWidth(utf8, size);
}

float Renderer::lineHeight(TextSize size) const noexcept {
  return impl_->atlas.metrics(size).lineHeight * impl_->textScale;
}

void Renderer::end() noexcept {
  Impl& m = *impl_;
  const std::size_t quads = m.vertices.size() / 4;
  m.last = {quads, m.dropped};
  glViewport(0, 0, m.viewport.width, m.viewport.height);
  glClearColor(m.clear.r, m.clear.g, m.clear.b, m.clear.a);
  glClear(GL_COLOR_BUFFER_BIT);
  if (quads == 0) return;
  glUseProgram(m.program);
  glUniform2f(m.uViewport, static_cast<float>(m.viewport.width), static_cast<float>(m.viewport.height));
  glUniform1i(m.uAtlas, 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, m.texture);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(m.vertices.size() * sizeof(Vertex)),
                  m.vertices.data());
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo);
  const auto stride = static_cast<GLsizei>(sizeof(Vertex));
  const auto attrib = [&](GLint loc, GLint n, std::size_t offsetFloats) {
    if (loc < 0) return;
    glEnableVertexAttribArray(static_cast<GLuint>(loc));
    glVertexAttribPointer(static_cast<GLuint>(loc), n, GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(offsetFloats * sizeof(float)));
  };
  attrib(m.aPos, 2, 0);
  attrib(m.aColour, 4, 2);
  attrib(m.aP0, 4, 6);
  attrib(m.aP1, 2, 10);
  glEnable(GL_BLEND);
  // Straight alpha over an opaque frame; the frame's own alpha stays 1.
  glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glDisable(GL_DEPTH_TEST);
  glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(quads * 6), GL_UNSIGNED_SHORT, nullptr);
}

FrameStats Renderer::lastFrame() const noexcept { return impl_->last; }

Size Renderer::atlasSize() const noexcept { return {impl_->atlas.width(), impl_->atlas.height()}; }

std::size_t Renderer::gpuBytes() const noexcept {
  const Impl& m = *impl_;
  return m.maxQuads * 4 * sizeof(Vertex) + m.maxQuads * 6 * sizeof(GLushort) +
         static_cast<std::size_t>(m.atlas.width()) * static_cast<std::size_t>(m.atlas.height());
}

}  // namespace tandem::display
