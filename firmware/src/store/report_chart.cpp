#include "store/report_chart.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <vector>

#include "display/figure.hpp"
#include "display/renderer.hpp"
#include "store/csv_text.hpp"

namespace tandem::store {
namespace {

using namespace tandem::display;

// Everything in units of 1/720 of the figure's height, as the screens are (text scales so).
constexpr Size kFigure{2400, 1125};
constexpr Rgba kScoreColour = hex(0x5ec8ff);
constexpr Rgba kRangeColour = hex(0x7ee081);
constexpr Rgba kShortColour = hex(0xff9f43);  // a range short of its target

struct Canvas {
  Renderer& r;
  float u;
  Rect box(float x, float y, float w, float h) const { return {x * u, y * u, w * u, h * u}; }
};

// The sessions charted: the latest kTrendHistoryMax, as the trend uses.
std::vector<const ReportSession*> charted(const RoutineTrend& t) {
  const std::size_t n = t.progress.costHistory.size();
  return {t.sessions.end() - static_cast<std::ptrdiff_t>(n), t.sessions.end()};
}

// Scores (or costs) per session, Sen's line through them, and under each its date and reps.
void scoreChart(const Canvas& c, Rect area, const RoutineTrend& t) {
  Renderer& r = c.r;
  const auto sessions = charted(t);
  const bool scored = std::ranges::all_of(sessions, [](auto* s) { return s->score.has_value(); });
  std::vector<double> y;
  for (const ReportSession* s : sessions)
    y.push_back(scored ? static_cast<double>(*s->score)
                       : static_cast<double>(s->stored.record.sessionCost));
  double hi = 100;
  if (!scored) hi = std::max(1e-6, *std::ranges::max_element(y) * 1.15);
  const float labelH = r.lineHeight(TextSize::Small);
  r.text({area.x, area.y, area.w, labelH}, scored ? "Score (0 to 100), higher is better"
                                                  : "Session cost, lower is better",
         TextSize::Small, theme::kTextDim);
  // Room beside the first and last points for their labels.
  const Rect plot{area.x + 60 * c.u, area.y + labelH + 36 * c.u, area.w - 120 * c.u,
                  area.h - 3 * labelH - 50 * c.u};
  const std::size_t n = y.size();
  // Sessions of one day are told apart by their time.
  const bool oneDay = utcText(sessions.front()->stored.record.startUnixMs, "%F") ==
                      utcText(sessions.back()->stored.record.startUnixMs, "%F");
  const auto xAt = [&](double i) {
    return n == 1 ? plot.x + plot.w / 2
                  : plot.x + plot.w * static_cast<float>(i / static_cast<double>(n - 1));
  };
  const auto yAt = [&](double v) {
    return plot.y + plot.h * (1.0f - static_cast<float>(std::clamp(v, 0.0, hi) / hi));
  };
  for (double g : {0.0, 0.5, 1.0})  // grid at 0, half and full
    r.capsule({plot.x, yAt(g * hi)}, {plot.x + plot.w, yAt(g * hi)}, 1.0f * c.u, theme::kPanel);
  r.capsule({plot.x, plot.y + plot.h}, {plot.x + plot.w, plot.y + plot.h}, 1.5f * c.u,
            theme::kTextDim);
  if (n >= 2) {  // Sen's line (store/progress.hpp), in the charted unit
    const Progress line = progressOf(y);
    const double endV = line.intercept + line.slope * static_cast<double>(n - 1);
    r.capsule({xAt(0), yAt(line.intercept)}, {xAt(static_cast<double>(n - 1)), yAt(endV)},
              4 * c.u, theme::kAccent);
  }
  for (std::size_t i = 1; i < n; ++i)
    r.capsule({xAt(static_cast<double>(i - 1)), yAt(y[i - 1])},
              {xAt(static_cast<double>(i)), yAt(y[i])}, 2 * c.u, theme::kTextDim);
  // Labels on every session while they fit, else on every k-th.
  const std::size_t every = std::max<std::size_t>(1, (n * 120 + 1279) / 1280);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = xAt(static_cast<double>(i));
    r.disc({x, yAt(y[i])}, 8 * c.u, kScoreColour);
    if (i % every != 0 && i + 1 != n) continue;
    char v[32];
    std::snprintf(v, sizeof v, scored ? "%.0f" : "%.1f", y[i]);
    const float w = 140 * c.u;
    r.text({x - w / 2, yAt(y[i]) - labelH - 12 * c.u, w, labelH}, v, TextSize::Small, theme::kText,
           Align::Centre);
    const SessionRecord& rec = sessions[i]->stored.record;
    r.text({x - w / 2, plot.y + plot.h + 8 * c.u, w, labelH},
           utcText(rec.startUnixMs, oneDay ? "%H:%M:%S" : "%d %b"), TextSize::Small, theme::kTextDim,
           Align::Centre);
    if (rec.reps.known()) {
      char reps[32];
      std::snprintf(reps, sizeof reps, "%u of %u", rec.reps.counted, rec.reps.target);
      r.text({x - w / 2, plot.y + plot.h + 8 * c.u + labelH, w, labelH}, reps, TextSize::Small,
             rec.reps.counted >= rec.reps.target ? kRangeColour : kShortColour, Align::Centre);
    }
  }
}

// Per worked angle (the largest targets first), one bar per session: the range reached, and the
// expert's range as a line across.
void rangeChart(const Canvas& c, Rect area, const RoutineTrend& t) {
  Renderer& r = c.r;
  const auto sessions = charted(t);
  const ReportSession* last = nullptr;
  for (const ReportSession* s : sessions)
    if (s->stored.record.reps.known()) last = s;
  const float labelH = r.lineHeight(TextSize::Small);
  if (last == nullptr) {
    r.text({area.x, area.y, area.w, 2 * labelH},
           "Range of motion: not measured (the routine does not repeat a movement)",
           TextSize::Small, theme::kTextDim);
    return;
  }
  const SessionReps& latest = last->stored.record.reps;
  std::vector<std::size_t> angles;
  for (std::size_t a = 0; a < kMotionAngleCount; ++a)
    if (latest.worked(a)) angles.push_back(a);
  std::ranges::stable_sort(angles, [&](std::size_t a, std::size_t b) {
    return latest.rangeTarget[a] > latest.rangeTarget[b];
  });
  if (angles.size() > kReportAngles) angles.resize(kReportAngles);
  r.text({area.x, area.y, area.w, labelH}, "Range of motion, white line: the expert's",
         TextSize::Small, theme::kTextDim);
  if (angles.empty()) return;
  const float rowH = (area.h - labelH - 10 * c.u) / static_cast<float>(angles.size());
  for (std::size_t k = 0; k < angles.size(); ++k) {
    const std::size_t a = angles[k];
    const Rect row{area.x, area.y + labelH + 10 * c.u + rowH * static_cast<float>(k), area.w, rowH};
    std::string name(motionAngleName(a));
    name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    char title[96];
    std::snprintf(title, sizeof title, "%s: %.0f\xc2\xb0 of %.0f\xc2\xb0 last time", name.c_str(),
                  static_cast<double>(latest.reached[a]), static_cast<double>(latest.rangeTarget[a]));
    r.text({row.x, row.y, row.w, labelH}, title, TextSize::Small, theme::kText);
    const Rect bars{row.x, row.y + labelH + 6 * c.u, row.w, row.h - labelH - 18 * c.u};
    r.roundedRect(bars, 6 * c.u, theme::kBackground);
    float hi = latest.rangeTarget[a];
    for (const ReportSession* s : sessions)
      if (s->stored.record.reps.known() && s->stored.record.reps.worked(a))
        hi = std::max(hi, s->stored.record.reps.reached[a]);
    hi = std::max(1.0f, hi * 1.1f);
    const float slot = bars.w / static_cast<float>(sessions.size());
    const float bottom = bars.y + bars.h;
    for (std::size_t i = 0; i < sessions.size(); ++i) {
      const SessionReps& reps = sessions[i]->stored.record.reps;
      if (!reps.known() || !reps.worked(a)) continue;
      const float h = bars.h * std::clamp(reps.reached[a] / hi, 0.0f, 1.0f);
      const float x = bars.x + slot * static_cast<float>(i) + slot * 0.2f;
      const bool shortOfTarget = reps.reached[a] < reps.rangeTarget[a] - 5.0f;
      r.roundedRect({x, bottom - h, slot * 0.6f, std::max(h, 2 * c.u)}, 3 * c.u,
                    shortOfTarget ? kShortColour : kRangeColour);
      const float ty = bottom - bars.h * std::clamp(reps.rangeTarget[a] / hi, 0.0f, 1.0f);
      r.capsule({x - slot * 0.1f, ty}, {x + slot * 0.7f, ty}, 2.5f * c.u, theme::kText);
    }
  }
}

void drawReport(Renderer& r, const ProfileReport& report) {
  const float u = static_cast<float>(kFigure.height) / 720.0f;
  const Canvas c{r, u};
  const float w = static_cast<float>(kFigure.width) / u;  // in units
  const float m = 24;
  r.text(c.box(m, 12, w * 0.6f, 60), report.profile.name + ": progress report", TextSize::Heading,
         theme::kText);
  char span[160];
  const std::size_t shown = std::min(report.routines.size(), kReportRoutines);
  if (report.sessions.empty()) {
    std::snprintf(span, sizeof span, "No sessions stored");
  } else {
    std::int64_t first = report.sessions.front().stored.record.startUnixMs, lastMs = first;
    for (const ReportSession& s : report.sessions) {
      first = std::min(first, s.stored.record.startUnixMs);
      lastMs = std::max(lastMs, s.stored.record.startUnixMs);
    }
    std::snprintf(span, sizeof span, "%zu sessions, %s to %s%s", report.sessions.size(),
                  utcText(first, "%d %b %Y").c_str(), utcText(lastMs, "%d %b %Y").c_str(),
                  report.routines.size() > shown ? " (more routines in the CSV)" : "");
  }
  r.text(c.box(w * 0.4f, 28, w * 0.6f - m, 40), span, TextSize::Small, theme::kTextDim,
         Align::Right);
  if (shown == 0) return;
  const float top = 84, gap = 16;
  const float panelH = (720 - top - m - gap * static_cast<float>(shown - 1)) /
                       static_cast<float>(shown);
  for (std::size_t k = 0; k < shown; ++k) {
    const RoutineTrend& t = report.routines[k];
    const float y = top + (panelH + gap) * static_cast<float>(k);
    r.roundedRect(c.box(m, y, w - 2 * m, panelH), 16 * u, theme::kPanel);
    const float pad = 18;
    // The trend in words across the panel's top (store/profile_report.hpp), its figures under.
    const Rect words = c.box(m + pad, y + pad * 0.6f, w - 2 * m - 2 * pad, 80);
    const std::string headline = trendHeadline(t), figures = trendFigures(t);
    const Rgba tc = t.progress.verdict == TrendVerdict::Improving     ? kRangeColour
                    : t.progress.verdict == TrendVerdict::GettingWorse ? kShortColour
                                                                        : theme::kText;
    const TextSize hs =
        r.textWidth(headline, TextSize::Body) <= words.w ? TextSize::Body : TextSize::Small;
    const float headH = r.lineHeight(hs);
    r.text({words.x, words.y, words.w, headH}, headline, hs, tc);
    r.text({words.x, words.y + headH, words.w, words.h - headH}, figures, TextSize::Small,
           theme::kTextDim);
    const float inner = y + pad + 84, innerH = panelH - pad - 84 - pad * 0.6f;
    const float chartW = (w - 2 * m - 3 * pad) * 0.55f;
    scoreChart(c, c.box(m + pad, inner, chartW, innerH), t);
    rangeChart(c, c.box(m + 2 * pad + chartW, inner, w - 2 * m - 3 * pad - chartW, innerH), t);
  }
}

}  // namespace

Result<void> drawReportChart(const ProfileReport& report, const std::string& pngPath) {
  return drawFigurePng(kFigure, pngPath, [&](Renderer& r) { drawReport(r, report); });
}

}  // namespace tandem::store
