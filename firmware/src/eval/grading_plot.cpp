#include "eval/grading_plot.hpp"

#include <algorithm>
#include <cstdio>

#include "display/figure.hpp"
#include "display/renderer.hpp"

namespace tandem::eval {

Result<void> plotCosts(const std::vector<GroupResult>& groups, const std::string& pngPath) {
  using namespace tandem::display;
  const int rowH = 56, top = 70, left = 440, right = 40;
  const Size size{1280, top + rowH * 2 * int(std::max<std::size_t>(groups.size(), 1)) + 30};
  return drawFigurePng(size, pngPath, [&](Renderer& g) {
    g.text(
        {20, 14, float(size.width - 40), 40},
        "Session cost per performance: correct (blue) and mistaken (orange); axis 0 to the row's "
        "largest",
        TextSize::Body, theme::kText);
    const Rgba correct = hex(0x56b4e9), mistaken = hex(0xe69f00);
    float y = float(top);
    for (const GroupResult& grp : groups) {
      for (const auto* m : {&grp.paper, &grp.product}) {
        char label[96];
        std::snprintf(label, sizeof label, "%s, %s (AUC %.2f)", grp.name.c_str(),
                      m == &grp.paper ? "paper" : "product", double(m->auc));
        g.text({20, y + 12, float(left - 30), float(rowH)}, label, TextSize::Body, theme::kTextDim);
        const float x0 = float(left), x1 = float(size.width - right), yc = y + rowH / 2.0f;
        g.capsule({x0, yc}, {x1, yc}, 1.5f, theme::kPanel);
        float maxCost = 0;
        for (const Performance& p : m->performances) maxCost = std::max(maxCost, p.cost);
        if (maxCost <= 0) maxCost = 1;
        for (const Performance& p : m->performances) {
          const float x = x0 + (x1 - x0) * std::clamp(p.cost / maxCost, 0.0f, 1.0f);
          g.disc({x, yc + (p.mistaken ? 8.0f : -8.0f)}, 7.0f, p.mistaken ? mistaken : correct);
        }
        y += float(rowH);
      }
    }
  });
}

}  // namespace tandem::eval
