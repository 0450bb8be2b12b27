#include "virtual_kinect/depth_pictures.hpp"

#include <algorithm>
#include <cmath>

#include "core/colour_map.hpp"

namespace tandem::virt {

void falseColour(std::span<const std::uint16_t> mm, std::span<std::uint8_t> rgb) {
  for (std::size_t i = 0; i < mm.size(); ++i) {
    std::uint8_t r = 0, g = 0, b = 0;
    if (mm[i] != 0) {
      const float score = std::clamp((static_cast<float>(mm[i]) - 500.0f) / 3500.0f, 0.0f, 1.0f);
      const Rgb c = colourForScore(score);  // near red, far blue
      r = static_cast<std::uint8_t>(c.r * 255.0f);
      g = static_cast<std::uint8_t>(c.g * 255.0f);
      b = static_cast<std::uint8_t>(c.b * 255.0f);
    }
    rgb[3 * i] = r;
    rgb[3 * i + 1] = g;
    rgb[3 * i + 2] = b;
  }
}

namespace {

void plot(std::span<std::uint8_t> rgb, int w, int h, int x, int y, std::uint8_t r,
          std::uint8_t g, std::uint8_t b) {
  if (x < 0 || y < 0 || x >= w || y >= h) return;
  const auto i = static_cast<std::size_t>(y * w + x) * 3;
  rgb[i] = r;
  rgb[i + 1] = g;
  rgb[i + 2] = b;
}

}  // namespace

void drawTruthOverlay(std::span<std::uint8_t> rgb, const Intrinsics& in, const FrameTruth& t) {
  for (std::size_t j = 1; j < kJointCount; ++j) {
    const auto p = static_cast<std::size_t>(kJointParent[j]);
    const float du = t.u[j] - t.u[p], dv = t.v[j] - t.v[p];
    const int n = static_cast<int>(std::max(std::fabs(du), std::fabs(dv))) + 1;
    for (int k = 0; k <= n; ++k) {
      const float a = static_cast<float>(k) / static_cast<float>(n);
      plot(rgb, in.width, in.height, static_cast<int>(t.u[p] + du * a),
           static_cast<int>(t.v[p] + dv * a), 255, 255, 255);
    }
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const bool vis = t.visible[j];
    for (int dy = -3; dy <= 3; ++dy)
      for (int dx = -3; dx <= 3; ++dx)
        plot(rgb, in.width, in.height, static_cast<int>(t.u[j]) + dx, static_cast<int>(t.v[j]) + dy,
             vis ? 0 : 255, vis ? 255 : 0, 0);
  }
}

}  // namespace tandem::virt
