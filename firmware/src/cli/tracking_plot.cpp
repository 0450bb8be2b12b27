#include "cli/tracking_plot.hpp"

#include <algorithm>
#include <cstdio>

#include "display/figure.hpp"
#include "display/renderer.hpp"

namespace tandem::cli {

Result<void> plotJointErrors(const std::string& path, const std::array<float, kJointCount>& single,
                             const std::array<float, kJointCount>& fused) {
  using namespace tandem::display;
  const Size size{1280, 720};
  return drawFigurePng(size, path, [&](Renderer& g) {
    g.text({40, 16, 900, 50}, "Joint error (cm)", TextSize::Heading, theme::kText);
    constexpr Rgba kSingle = hex(0xffc400), kFused = hex(0x4da3ff);
    g.roundedRect({900, 28, 24, 24}, 4, kSingle);
    g.text({932, 22, 150, 36}, "front", TextSize::Body, theme::kText);
    g.roundedRect({1060, 28, 24, 24}, 4, kFused);
    g.text({1092, 22, 180, 36}, "two", TextSize::Body, theme::kText);
    float top = 0.10f;
    for (std::size_t j = 0; j < kJointCount; ++j) top = std::max({top, single[j], fused[j]});
    const float x0 = 70, y0 = 600, plotH = 430,
                slot = (1240.0f - x0) / static_cast<float>(kJointCount);
    for (int cm = 0; cm <= static_cast<int>(top * 100.0f);
         cm += std::max(1, static_cast<int>(top * 100.0f) / 5)) {
      const float y = y0 - plotH * static_cast<float>(cm) / (top * 100.0f);
      g.roundedRect({x0, y, 1240 - x0, 1}, 0, theme::kPanel);
      char buf[16];
      std::snprintf(buf, sizeof buf, "%d", cm);
      g.text({10, y - 12, 50, 24}, buf, TextSize::Small, theme::kTextDim, Align::Right);
    }
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const float x = x0 + slot * static_cast<float>(j);
      const float hs = plotH * single[j] / top, hf = plotH * fused[j] / top;
      g.roundedRect({x + 0.12f * slot, y0 - hs, 0.36f * slot, hs}, 2, kSingle);
      g.roundedRect({x + 0.52f * slot, y0 - hf, 0.36f * slot, hf}, 2, kFused);
      // Short names fit a slot: HC Sp SC Hd, then shoulder, elbow, wrist, hand, hip, knee, ankle,
      // foot with the side's letter.
      static constexpr std::array<std::string_view, kJointCount> kShort = {
          "HC",  "Sp",  "SC",  "Hd",  "ShL", "ElL", "WrL", "HaL", "ShR", "ElR",
          "WrR", "HaR", "HiL", "KnL", "AnL", "FoL", "HiR", "KnR", "AnR", "FoR"};
      // Every other name a line lower: three-letter names are wider than a slot.
      const float row = (j % 2 == 0) ? 8.0f : 34.0f;
      g.text({x, y0 + row, slot, 30}, kShort[j], TextSize::Small, theme::kTextDim, Align::Centre);
    }
  });
}

}  // namespace tandem::cli
