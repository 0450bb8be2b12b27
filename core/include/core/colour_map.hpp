#pragma once
// Limb score to colour (SPEC §7 "Colour"): Z in [0, 1] maps to blue (1), aqua, green, yellow,
// red (0), linearly between those five stops; a colour-blind-safe palette as an option; grey for
// joints without data.

#include <cstdint>

namespace tandem {

struct Rgb {
  float r = 0, g = 0, b = 0;  // [0, 1]
  bool operator==(const Rgb&) const = default;
};

enum class Palette : std::uint8_t {
  BlueToRed,        // the paper's blue-aqua-green-yellow-red
  ColourBlindSafe,  // dark brown to pale blue, lightness rising with the score
};

inline constexpr Rgb kUngradedGrey{0.55f, 0.55f, 0.55f};

Rgb colourForScore(float score, Palette palette = Palette::BlueToRed) noexcept;

}  // namespace tandem
