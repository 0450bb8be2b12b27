#pragma once
// A figure drawn once off-screen and written as a PNG (the evaluations' plots): the off-screen
// backend and the renderer are set up at the figure's size, the screens' background is laid,
// draw() fills in the rest, and the frame is written to path.

#include <functional>
#include <string>

#include "core/result.hpp"
#include "display/geometry.hpp"

namespace tandem::display {

class Renderer;

Result<void> drawFigurePng(Size size, const std::string& path,
                           const std::function<void(Renderer&)>& draw);

}  // namespace tandem::display
