#include "core/colour_map.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace tandem {
namespace {

// Stops ordered from score 0 (wrong) to score 1 (good).
constexpr std::array<Rgb, 5> kBlueToRed = {{
    {1.0f, 0.0f, 0.0f},  // red
    {1.0f, 1.0f, 0.0f},  // yellow
    {0.0f, 1.0f, 0.0f},  // green
    {0.0f, 1.0f, 1.0f},  // aqua
    {0.0f, 0.0f, 1.0f},  // blue
}};

// Colour-blind safe: dark brown, vermillion, orange (Okabe-Ito), light sky blue, pale blue.
// The hues run along the blue-yellow axis that deuteranopes and protanopes keep, and the CIE L*
// lightness rises strictly from wrong to good (about 27, 54, 71, 79, 92, and monotonic between
// the stops: tests/unit/colour_map_test.cpp), so the order reads even without any hue at all.
constexpr std::array<Rgb, 5> kColourBlindSafe = {{
    {0.380f, 0.200f, 0.100f},
    {0.835f, 0.369f, 0.000f},
    {0.902f, 0.624f, 0.000f},
    {0.550f, 0.800f, 0.950f},
    {0.820f, 0.920f, 1.000f},
}};
}  // namespace

Rgb colourForScore(float score, Palette palette) noexcept {
  const auto& stops = palette == Palette::BlueToRed ? kBlueToRed : kColourBlindSafe;
  if (!std::isfinite(score)) return kUngradedGrey;
  const float x = std::clamp(score, 0.0f, 1.0f) * static_cast<float>(stops.size() - 1);
  const auto lo = std::min(static_cast<std::size_t>(x), stops.size() - 2);
  const float f = x - static_cast<float>(lo);
  const Rgb& a = stops[lo];
  const Rgb& b = stops[lo + 1];
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f};
}

}  // namespace tandem
