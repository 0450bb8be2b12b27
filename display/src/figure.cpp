#include "display/figure.hpp"

#include "display/offscreen_backend.hpp"
#include "display/renderer.hpp"

namespace tandem::display {

Result<void> drawFigurePng(Size size, const std::string& path,
                           const std::function<void(Renderer&)>& draw) {
  auto backend = OffscreenBackend::create(size);
  if (!backend) return std::unexpected(backend.error());
  auto renderer = Renderer::create(size);
  if (!renderer) return std::unexpected(renderer.error());
  if (auto r = (*backend)->beginFrame(); !r) return r;
  Renderer& g = **renderer;
  g.begin(size, theme::kBackground);
  draw(g);
  g.end();
  if (auto r = (*backend)->present(); !r) return r;
  return (*backend)->writePng(path);
}

}  // namespace tandem::display
