// The kiosk's screens (SPEC §10) drawn on the renderer's primitives. Every size is a fraction of
// the frame's height (u), so the screens read the same at 720 or 1080 lines.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <span>

#include "display/layout.hpp"
#include "display/renderer.hpp"
#include "session_figures.hpp"

namespace tandem::display {

void drawScreen(Renderer& r, const Screen& screen, Size viewport) noexcept;

namespace {

constexpr Rgba kInfo = hex(0x5ec8ff);
constexpr Rgba kSuccess = hex(0x7ee081);
constexpr Rgba kWarning = theme::kAccent;
constexpr Rgba kError = hex(0xff6b6b);
constexpr Rgba kDarkText = hex(0x0b1426);

Rgba toRgba(Rgb c, float alpha = 1) { return {c.r, c.g, c.b, alpha}; }

Rgba mix(Rgba a, Rgba b, float t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t, 1};
}

struct Frame {
  Renderer& r;
  float w, h, u;  // width, height, one "unit" = 1/720 of the height
  Rect all() const { return {0, 0, w, h}; }
};

Frame start(Renderer& r, Size vp) {
  r.begin(vp, theme::kBackground);
  const auto h = static_cast<float>(vp.height);
  return {r, static_cast<float>(vp.width), h, h / 720.0f};
}

// Text centred vertically in box.
void textMiddle(Renderer& r, Rect box, std::string_view s, TextSize size, Rgba c, Align a) {
  const float th = std::min(box.h, r.textHeight(box.w, s, size));
  r.text({box.x, box.y + (box.h - th) / 2, box.w, box.h}, s, size, c, a);
}

// The largest of the given sizes at which s fits box on one line.
TextSize fitting(const Renderer& r, std::string_view s, float width,
                 std::initializer_list<TextSize> sizes) {
  for (TextSize t : sizes) {
    if (r.textWidth(s, t) <= width) return t;
  }
  return *(sizes.end() - 1);
}

// The largest of the given sizes at which s, wrapped to box's width, fits box's height.
TextSize fitBox(const Renderer& r, std::string_view s, Rect box, std::initializer_list<TextSize> sizes) {
  for (TextSize t : sizes) {
    if (r.textHeight(box.w, s, t) <= box.h) return t;
  }
  return *(sizes.end() - 1);
}

// Text in box at the largest size that fits it, centred vertically.
void textFit(Renderer& r, Rect box, std::string_view s, std::initializer_list<TextSize> sizes, Rgba c,
             Align a) {
  textMiddle(r, box, s, fitBox(r, s, box, sizes), c, a);
}

// One skeleton: light outlines of every limb and joint first, then the fills, so that outlines
// never cut across a neighbouring limb. limbColour[k] colours limb k and the joint at its child
// end; the root takes rootColour.
void drawSkeleton(Renderer& r, const Skeleton& s, const SkeletonFit& fit,
                  std::span<const Rgba, kLimbCount> limbColour, Rgba rootColour, Rgba outline,
                  bool drawOutline) {
  const float radius = limbRadius(fit);
  const float jointR = radius * 1.3f;
  const float headR = std::max(jointR, 0.11f * fit.scale);
  const float border = std::max(2.0f, radius * 0.22f);
  const auto jr = [&](std::size_t j) { return j == index(Joint::Head) ? headR : jointR; };
  if (drawOutline) {
    for (std::size_t k = 0; k < kLimbCount; ++k) {
      r.capsule(fit.project(s[limbParent(k)]), fit.project(s[limbChild(k)]), radius + border, outline);
    }
    for (std::size_t j = 0; j < kJointCount; ++j) r.disc(fit.project(s[j]), jr(j) + border, outline);
  }
  for (std::size_t k = 0; k < kLimbCount; ++k) {
    r.capsule(fit.project(s[limbParent(k)]), fit.project(s[limbChild(k)]), radius, limbColour[k]);
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    r.disc(fit.project(s[j]), jr(j), j == kRootJoint ? rootColour : limbColour[j - 1]);
  }
}

// The user's limb colours: the score through the palette (SPEC §7), grey where the limb is not
// graded or one of its joints has no data.
std::array<Rgba, kLimbCount> userColours(const Skeleton& s,
                                         const std::array<float, kLimbCount>& scores, Palette p) {
  std::array<Rgba, kLimbCount> c{};
  for (std::size_t k = 0; k < kLimbCount; ++k) {
    const bool noData = s.state[limbChild(k)] == TrackingState::NotTracked ||
                        s.state[limbParent(k)] == TrackingState::NotTracked;
    c[k] = toRgba(noData ? kUngradedGrey : colourForScore(scores[k], p));
  }
  return c;
}

std::array<Rgba, kLimbCount> uniformColours(const Skeleton& s, Rgba colour) {
  std::array<Rgba, kLimbCount> c{};
  for (std::size_t k = 0; k < kLimbCount; ++k) {
    const bool noData = s.state[limbChild(k)] == TrackingState::NotTracked ||
                        s.state[limbParent(k)] == TrackingState::NotTracked;
    c[k] = noData ? toRgba(kUngradedGrey, colour.a) : colour;
  }
  return c;
}

void progressBar(Renderer& r, Rect box, float progress, Rgba fill) {
  const float p = std::isfinite(progress) ? std::clamp(progress, 0.0f, 1.0f) : 0.0f;
  r.roundedRect(box, box.h / 2, theme::kPanel);
  const float inset = std::max(2.0f, box.h * 0.12f);
  const Rect inner{box.x + inset, box.y + inset, box.w - 2 * inset, box.h - 2 * inset};
  if (p > 0) r.roundedRect({inner.x, inner.y, std::max(inner.h, inner.w * p), inner.h}, inner.h / 2, fill);
}

// ---- idle --------------------------------------------------------------------------------------

void drawIdle(const Frame& f, const IdleScreen& s) {
  Renderer& r = f.r;
  const float m = 30 * f.u;
  const bool ask = s.askProfile && !s.profiles.empty();
  float nameW = 0;
  if (!s.userName.empty() && !ask) {
    nameW = std::min(f.w * 0.4f, r.textWidth(s.userName, TextSize::Body));
    textMiddle(r, {f.w - m - nameW, m, nameW, 90 * f.u}, s.userName, TextSize::Body, theme::kTextDim,
               Align::Right);
  }
  const Rect title{m, m, f.w - 3 * m - nameW, 90 * f.u};
  textFit(r, title, ask ? "Who are you?" : "Choose your exercise", {TextSize::Title, TextSize::Heading},
          theme::kText, Align::Left);
  const float top = 134 * f.u, rowH = 86 * f.u, gap = 12 * f.u;
  const float listBottom = f.h - 190 * f.u;
  const auto rows = static_cast<std::size_t>(std::max(1.0f, std::floor((listBottom - top + gap) / (rowH + gap))));
  // The list: the profiles while asking who is there, else the routines.
  const std::size_t n = ask ? s.profiles.size() : s.routines.size();
  const std::size_t selected = ask ? s.profile : s.selected;
  if (n == 0) {
    textMiddle(r, {m, top, f.w - 2 * m, listBottom - top}, "No exercises installed yet", TextSize::Heading,
               theme::kTextDim, Align::Centre);
  }
  // Scroll so that the selected row is always in view.
  std::size_t first = 0;
  if (n > rows && selected >= rows / 2) first = std::min(selected - rows / 2, n - rows);
  static const std::string kNoDetail;
  for (std::size_t i = first; i < std::min(n, first + rows); ++i) {
    const Rect row{m, top + static_cast<float>(i - first) * (rowH + gap), f.w - 2 * m, rowH};
    const bool sel = i == selected;
    const std::string& name = ask ? s.profiles[i] : s.routines[i].name;
    const std::string& detail = ask ? kNoDetail : s.routines[i].detail;
    r.roundedRect(row, 18 * f.u, sel ? theme::kAccent : theme::kPanel);
    const Rgba fg = sel ? kDarkText : theme::kText;
    // The detail keeps its width; the name takes the rest of the row.
    const float pad = 28 * f.u;
    const float detailW = detail.empty() ? 0.0f : std::min(row.w * 0.4f, r.textWidth(detail, TextSize::Body));
    const Rect nameBox{row.x + pad, row.y, row.w - 3 * pad - detailW, row.h};
    textFit(r, nameBox, name, {TextSize::Heading, TextSize::Body, TextSize::Small}, fg, Align::Left);
    if (!detail.empty()) {
      const Rect detailBox{row.x + row.w - pad - detailW, row.y, detailW, row.h};
      textMiddle(r, detailBox, detail, TextSize::Body, sel ? kDarkText : theme::kTextDim, Align::Right);
    }
  }
  if (n > rows) {  // more below or above: say so, quietly
    char more[48];
    std::snprintf(more, sizeof more, "%zu of %zu", selected + 1, n);
    r.text({m, listBottom, f.w - 2 * m, 40 * f.u}, more, TextSize::Small, theme::kTextDim, Align::Right);
  }
  const Rect button{f.w * 0.22f, f.h - 150 * f.u, f.w * 0.56f, 100 * f.u};
  r.roundedRect(button, button.h / 2, theme::kText);
  textFit(r, button, ask ? "START: that's me" : "Press START", {TextSize::Title, TextSize::Heading}, kDarkText,
          Align::Centre);
  const char* hint = ask            ? "NEXT shows the next name"
                     : s.calibrated ? "NEXT changes the exercise"
                                    : "START measures you first (stand still 2 seconds)";
  r.text({m, f.h - 44 * f.u, f.w - 2 * m, 40 * f.u}, hint, TextSize::Small, theme::kTextDim, Align::Centre);
}

// ---- calibration -------------------------------------------------------------------------------

void drawCalibration(const Frame& f, const CalibrationScreen& s, Renderer& r) {
  const float m = 30 * f.u;
  textFit(r, {m, m, f.w - 2 * m, 160 * f.u}, s.instruction, {TextSize::Title, TextSize::Heading, TextSize::Body},
          theme::kText, Align::Centre);
  // A failure's reason needs room for two lines of body text.
  const float top = 200 * f.u, bottom = f.h - (s.phase == CalibrationPhase::Failed ? 250.0f : 190.0f) * f.u;
  const std::size_t n = std::max<std::size_t>(1, s.sensors.size());
  const float gap = 24 * f.u;
  const float pw = (f.w - 2 * m - gap * static_cast<float>(n - 1)) / static_cast<float>(n);
  // All sensors' skeletons at one scale so they compare.
  float scale = 1e9f;
  const float labelH = 50 * f.u;
  for (std::size_t i = 0; i < s.sensors.size(); ++i) {
    const Rect panel{m + static_cast<float>(i) * (pw + gap), top, pw, bottom - top};
    const Rect fig{panel.x, panel.y + labelH, panel.w, panel.h - labelH - 10 * f.u};
    if (s.sensors[i].connected) scale = std::min(scale, scaleToFit(extentOf(s.sensors[i].skeleton), fig));
  }
  for (std::size_t i = 0; i < s.sensors.size(); ++i) {
    const SensorView& v = s.sensors[i];
    const Rect panel{m + static_cast<float>(i) * (pw + gap), top, pw, bottom - top};
    r.roundedRect(panel, 20 * f.u, theme::kPanel);
    r.text({panel.x, panel.y + 8 * f.u, panel.w, labelH}, v.name, TextSize::Body, theme::kTextDim,
           Align::Centre);
    const Rect fig{panel.x, panel.y + labelH, panel.w, panel.h - labelH - 10 * f.u};
    if (!v.connected) {
      textMiddle(r, fig, "Not connected", TextSize::Heading, kWarning, Align::Centre);
      continue;
    }
    if (!v.skeleton.anyTracked()) {
      textMiddle(r, fig, "Cannot see you", TextSize::Heading, kWarning, Align::Centre);
      continue;
    }
    const auto fit = fitExtent(extentOf(v.skeleton), fig, scale);
    const auto colours = uniformColours(v.skeleton, theme::kExpert);
    drawSkeleton(r, v.skeleton, fit, colours, theme::kExpert, theme::kOutline, false);
  }
  const Rect status{m, bottom + 20 * f.u, f.w - 2 * m, f.h - bottom - 40 * f.u};
  char line[96];
  switch (s.phase) {
    case CalibrationPhase::Collecting:
      r.text({status.x, status.y, status.w, 60 * f.u}, "Hold still", TextSize::Heading, theme::kText,
             Align::Centre);
      progressBar(r, {status.x + status.w * 0.15f, status.y + 80 * f.u, status.w * 0.7f, 44 * f.u},
                  s.progress, theme::kAccent);
      break;
    case CalibrationPhase::Succeeded:
      r.text({status.x, status.y, status.w, 70 * f.u}, "Done, you are measured", TextSize::Title,
             kSuccess, Align::Centre);
      std::snprintf(line, sizeof line, "Sensors agree within %.0f mm", static_cast<double>(s.residualMm));
      r.text({status.x, status.y + 85 * f.u, status.w, 50 * f.u}, line, TextSize::Body, theme::kTextDim,
             Align::Centre);
      break;
    case CalibrationPhase::Failed:
      r.text({status.x, status.y, status.w, 70 * f.u}, "Could not measure you", TextSize::Title, kWarning,
             Align::Centre);
      textFit(r, {status.x, status.y + 76 * f.u, status.w, status.h - 76 * f.u}, s.reason,
              {TextSize::Body, TextSize::Small}, theme::kText, Align::Centre);
      break;
  }
}

// ---- countdown ---------------------------------------------------------------------------------

void drawCountdown(const Frame& f, const CountdownScreen& s) {
  Renderer& r = f.r;
  const float m = 30 * f.u;
  textFit(r, {m, 30 * f.u, f.w - 2 * m, 100 * f.u}, s.routineName, {TextSize::Title, TextSize::Heading, TextSize::Body},
          theme::kText, Align::Centre);
  char digits[16];
  if (s.secondsLeft > 0) std::snprintf(digits, sizeof digits, "%d", s.secondsLeft);
  else std::snprintf(digits, sizeof digits, "GO");
  const Point c{f.w / 2, f.h * 0.50f};
  const float ringR = std::max(210 * f.u, r.textWidth(digits, TextSize::Huge) / 2 + 30 * f.u);
  r.disc(c, ringR, theme::kAccent);
  r.disc(c, ringR - 16 * f.u, theme::kPanel);
  textMiddle(r, {c.x - ringR, c.y - ringR, 2 * ringR, 2 * ringR}, digits, TextSize::Huge, theme::kText,
             Align::Centre);
  textFit(r, {m, f.h - 110 * f.u, f.w - 2 * m, 90 * f.u}, s.hint, {TextSize::Heading, TextSize::Body, TextSize::Small},
          theme::kTextDim, Align::Centre);
}

// ---- session -----------------------------------------------------------------------------------

void legend(Renderer& r, Rect box, Palette p, float u) {
  const float labelH = r.lineHeight(TextSize::Small);
  const Rect bar{box.x + box.w * 0.25f, box.y + labelH, box.w * 0.5f, box.h - 2 * labelH};
  constexpr int kSteps = 24;
  const float stepH = bar.h / kSteps;
  for (int i = 0; i < kSteps; ++i) {
    const float score = 1.0f - (static_cast<float>(i) + 0.5f) / kSteps;
    r.roundedRect({bar.x, bar.y + static_cast<float>(i) * stepH, bar.w, stepH + 0.5f}, 0,
                  toRgba(colourForScore(score, p)));
  }
  const float lw = box.w * 2;
  r.text({box.x + box.w / 2 - lw / 2, box.y - 4 * u, lw, labelH}, "good", TextSize::Small, theme::kTextDim,
         Align::Centre);
  r.text({box.x + box.w / 2 - lw / 2, bar.y + bar.h + 4 * u, lw, labelH}, "wrong", TextSize::Small,
         theme::kTextDim, Align::Centre);
}

void drawSession(const Frame& f, const SessionScreen& s, Renderer& r) {
  const RendererOptions& o = r.options();
  const bool beside = s.showExpert && o.expertStyle == ExpertStyle::Beside;
  const bool ghost = s.showExpert && o.expertStyle == ExpertStyle::Ghost;
  const SessionLayout l = sessionLayout({static_cast<int>(f.w), static_cast<int>(f.h)}, beside);

  if (!s.routineName.empty()) {
    r.text({l.caption.x, l.caption.y - 10 * f.u, l.caption.w, 36 * f.u}, s.routineName, TextSize::Small,
           theme::kTextDim, Align::Left);
  }
  if (!s.notice.empty()) {
    // Over the top right, in the accent colour: a state of the box, not an instruction.
    r.text({l.caption.x, l.caption.y - 10 * f.u, l.caption.w, 36 * f.u}, s.notice, TextSize::Body,
           theme::kAccent, Align::Right);
  }
  if (s.stepScore >= 0 && s.notice.empty()) {
    char score[32];
    std::snprintf(score, sizeof score, "This step: %d", s.stepScore);
    r.text({l.caption.x, l.caption.y - 10 * f.u, l.caption.w, 36 * f.u}, score, TextSize::Body,
           theme::kText, Align::Right);
  }
  textFit(r, {l.caption.x, l.caption.y + 12 * f.u, l.caption.w, l.caption.h - 12 * f.u}, s.stepCaption,
          {TextSize::Title, TextSize::Heading, TextSize::Body}, theme::kText, Align::Centre);

  const Extent eu = extentOf(s.user);
  const auto colours = userColours(s.user, s.limbScores, o.palette);
  const Rgba root = theme::kOutline;
  if (o.view == SkeletonView::ThreeQuarter) {
    drawSessionFigures3d(r, {s, l, colours, beside, ghost, f.u});
  } else if (beside) {
    const Extent ee = extentOf(s.expert);
    const float scale = std::min(scaleToFit(eu, l.user), scaleToFit(ee, l.expert));
    r.text(l.userLabel, "You", TextSize::Body, theme::kTextDim, Align::Centre);
    r.text(l.expertLabel, "Expert", TextSize::Body, theme::kTextDim, Align::Centre);
    r.roundedRect(l.expert, 20 * f.u, theme::kPanel);
    drawSkeleton(r, s.expert, fitExtent(ee, l.expert, scale), uniformColours(s.expert, theme::kExpert),
                 theme::kExpert, theme::kOutline, false);
    drawSkeleton(r, s.user, fitExtent(eu, l.user, scale), colours, root, theme::kOutline, true);
  } else if (ghost) {
    // One fit for both so that the expert stands exactly where the user is compared to.
    const Extent e = merged(eu, extentOf(s.expert));
    const SkeletonFit fit = fitExtent(e, l.user, scaleToFit(e, l.user));
    r.text(l.userLabel, "You, and the expert behind you", TextSize::Body, theme::kTextDim, Align::Centre);
    // Faint but opaque (pre-mixed with the background): overlapping limbs of the ghost do not
    // add up to brighter patches.
    const Rgba ghostColour = mix(theme::kBackground, theme::kExpert, 0.38f);
    drawSkeleton(r, s.expert, fit, uniformColours(s.expert, ghostColour), ghostColour, ghostColour, false);
    drawSkeleton(r, s.user, fit, colours, root, theme::kOutline, true);
  } else {
    const SkeletonFit fit = fitExtent(eu, l.user, scaleToFit(eu, l.user));
    drawSkeleton(r, s.user, fit, colours, root, theme::kOutline, true);
  }
  legend(r, l.legend, o.palette, f.u);

  if (!s.cue.empty()) {
    // The coach's words (SPEC §7.2), as large as they fit: read from 3 m away.
    textFit(r, l.worstLimb, s.cue, {TextSize::Title, TextSize::Heading, TextSize::Body},
            s.praise ? kSuccess : theme::kAccent, Align::Centre);
  }
  Rect bar = l.progress;
  if (!s.repetitions.empty()) {
    // The count of the moment (SPEC §8) where the eye already looks for how far along it is.
    bar.w = l.repetitions.x - 20 * f.u - bar.x;
    textFit(r, l.repetitions, s.repetitions, {TextSize::Title, TextSize::Heading, TextSize::Body},
            theme::kText, Align::Right);
  }
  progressBar(r, bar, s.progress, theme::kText);
}

// ---- result ------------------------------------------------------------------------------------

void chart(Renderer& r, Rect box, const ResultScreen& s, float u) {
  r.roundedRect(box, 20 * u, theme::kPanel);
  const float pad = 36 * u;
  const Rect plot{box.x + pad, box.y + pad, box.w - 2 * pad, box.h - 2 * pad};
  const std::size_t n = s.costHistory.size();
  if (n == 0) return;
  const auto nf = static_cast<float>(n);
  const float trendEnd = s.trendIntercept + s.trendSlope * (nf - 1);
  const bool trend = s.verdict != TrendVerdict::NotEnoughData && n >= 2;
  float hi = 0;
  for (float c : s.costHistory) hi = std::max(hi, std::isfinite(c) ? c : 0.0f);
  if (trend) hi = std::max({hi, s.trendIntercept, trendEnd});
  hi = hi > 0 ? hi * 1.1f : 1.0f;
  const auto at = [&](float i, float cost) {
    const float x = n == 1 ? plot.x + plot.w / 2 : plot.x + plot.w * i / (nf - 1);
    return Point{x, plot.y + plot.h * (1.0f - std::clamp(cost, 0.0f, hi) / hi)};
  };
  r.capsule({plot.x, plot.y + plot.h}, {plot.x + plot.w, plot.y + plot.h}, 1.5f * u, theme::kTextDim);
  // The trend under the sessions, so that every session's point stays visible.
  if (trend) r.capsule(at(0, s.trendIntercept), at(nf - 1, trendEnd), 4 * u, theme::kAccent);
  for (std::size_t i = 1; i < n; ++i) {
    r.capsule(at(static_cast<float>(i - 1), s.costHistory[i - 1]), at(static_cast<float>(i), s.costHistory[i]),
              2.5f * u, theme::kTextDim);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const bool last = i + 1 == n;
    r.disc(at(static_cast<float>(i), s.costHistory[i]), (last ? 11 : 6) * u, last ? theme::kText : theme::kTextDim);
  }
}

void drawResult(const Frame& f, const ResultScreen& s, Renderer& r) {
  const float m = 30 * f.u;
  r.text({m, m, f.w - 2 * m, 90 * f.u}, "Your result", TextSize::Title, theme::kText);
  r.text({m, m + 86 * f.u, f.w * 0.45f, 50 * f.u}, s.routineName, TextSize::Body, theme::kTextDim);
  const float colW = f.w * 0.42f;
  float y = 190 * f.u;
  // The score and its word (SPEC §7.2); the cost stays in the export and --json.
  r.text({m, y, colW, 50 * f.u}, "Score (0 to 100)", TextSize::Small, theme::kTextDim);
  char score[16];
  std::snprintf(score, sizeof score, "%d", s.score);
  const Rgba scoreColour = s.score >= 85 ? kSuccess : s.score >= 60 ? kInfo : theme::kText;
  r.text({m, y + 36 * f.u, colW, 100 * f.u}, score, TextSize::Title, scoreColour);
  // The word beside the number, as large as fits the rest of the column.
  const float numberW = r.textWidth(score, TextSize::Title) + 24 * f.u;
  const Rect wordBox{m + numberW, y + 36 * f.u, std::max(0.0f, colW - numberW), 90 * f.u};
  textMiddle(r, wordBox, s.scoreWord,
             fitting(r, s.scoreWord, wordBox.w, {TextSize::Heading, TextSize::Body, TextSize::Small}),
             scoreColour, Align::Left);
  y += 160 * f.u;
  r.text({m, y, colW, 50 * f.u}, s.advice.empty() ? "Next time" : "Work on", TextSize::Small,
         theme::kTextDim);
  y += 44 * f.u;
  const float adviceH = 150 * f.u;
  textFit(r, {m, y, colW, adviceH}, s.advice.empty() ? std::string_view("Keep it up") : s.advice,
          {TextSize::Heading, TextSize::Body, TextSize::Small}, theme::kText, Align::Left);
  y += adviceH + 20 * f.u;
  if (s.steps > 0) {
    char steps[64];
    std::snprintf(steps, sizeof steps, "Steps done: %zu of %zu", s.stepsDone, s.steps);
    r.text({m, y, colW, 50 * f.u}, steps, TextSize::Body, theme::kTextDim);
    y += 46 * f.u;
  }
  // The repetitions and the main joint's range against the expert's (SPEC §8).
  for (const std::string* line : {&s.repetitions, &s.rangeOfMotion}) {
    if (line->empty()) continue;
    textFit(r, {m, y, colW, 46 * f.u}, *line, {TextSize::Body, TextSize::Small}, theme::kText,
            Align::Left);
    y += 46 * f.u;
  }
  const ResultLayout l = resultLayout({static_cast<int>(f.w), static_cast<int>(f.h)}, s.showErrorPose);
  if (s.showErrorPose) {
    // The moment to work on above, the history below it.
    r.text(l.poseLabel, "You (the expert behind you)", TextSize::Small, theme::kTextDim);
    drawErrorPose(r, l.pose, s, f.u);
  }
  const Rect box = l.chart;
  r.text(l.chartLabel, "Your sessions, oldest to today", TextSize::Small, theme::kTextDim);
  chart(r, box, s, f.u);
  const char* verdict = trendWords(s.verdict);
  Rgba vc = theme::kTextDim;
  switch (s.verdict) {
    case TrendVerdict::Improving: vc = kInfo; break;
    case TrendVerdict::NoClearTrend: vc = theme::kText; break;
    case TrendVerdict::GettingWorse: vc = kWarning; break;
    case TrendVerdict::NotEnoughData: break;
  }
  const TextSize vs = fitting(r, verdict, box.w, {TextSize::Title, TextSize::Heading, TextSize::Body});
  r.text(l.verdict, verdict, vs, vc, Align::Centre);
}

// ---- messages ----------------------------------------------------------------------------------

void drawMessage(const Frame& f, const MessageScreen& s, Renderer& r) {
  const float m = 40 * f.u;
  Rgba accent = kInfo;
  const char* mark = "i";
  switch (s.kind) {
    case MessageKind::Info: break;
    case MessageKind::Success: accent = kSuccess; mark = nullptr; break;  // a tick, drawn
    case MessageKind::Warning: accent = kWarning; mark = "!"; break;
    case MessageKind::Error: accent = kError; mark = "!"; break;
  }
  const float markR = 70 * f.u;
  const Point c{m + markR, m + markR + 10 * f.u};
  r.disc(c, markR, accent);
  if (mark != nullptr) {
    textMiddle(r, {c.x - markR, c.y - markR, 2 * markR, 2 * markR}, mark, TextSize::Title, kDarkText, Align::Centre);
  } else {  // Latin-1 has no tick: two strokes
    const float k = markR * 0.5f, t = 8 * f.u;
    r.capsule({c.x - k, c.y}, {c.x - k * 0.25f, c.y + k * 0.75f}, t, kDarkText);
    r.capsule({c.x - k * 0.25f, c.y + k * 0.75f}, {c.x + k, c.y - k * 0.7f}, t, kDarkText);
  }
  const float tx = c.x + markR + 36 * f.u;
  const Rect titleBox{tx, m, f.w - tx - m, 2 * markR + 20 * f.u};
  textFit(r, titleBox, s.title, {TextSize::Title, TextSize::Heading, TextSize::Body}, theme::kText, Align::Left);
  float y = titleBox.y + titleBox.h + 40 * f.u;
  const float bottom = f.h - m;
  for (const std::string& line : s.lines) {
    if (y + r.lineHeight(TextSize::Heading) > bottom) break;
    r.disc({m + 14 * f.u, y + r.lineHeight(TextSize::Heading) * 0.5f}, 9 * f.u, accent);
    const float used = r.text({m + 44 * f.u, y, f.w - 2 * m - 44 * f.u, bottom - y}, line, TextSize::Heading,
                              theme::kText);
    y += used + 18 * f.u;
  }
}

}  // namespace

void drawScreen(Renderer& r, const Screen& screen, Size viewport) noexcept {
  const Frame f = start(r, viewport);
  std::visit(
      [&](const auto& s) {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, IdleScreen>) drawIdle(f, s);
        else if constexpr (std::is_same_v<T, CalibrationScreen>) drawCalibration(f, s, r);
        else if constexpr (std::is_same_v<T, CountdownScreen>) drawCountdown(f, s);
        else if constexpr (std::is_same_v<T, SessionScreen>) drawSession(f, s, r);
        else if constexpr (std::is_same_v<T, ResultScreen>) drawResult(f, s, r);
        else drawMessage(f, s, r);
      },
      screen);
}

const char* trendWords(TrendVerdict v) noexcept {
  switch (v) {
    case TrendVerdict::Improving: return "You are improving";
    case TrendVerdict::NoClearTrend: return "No clear trend yet";
    case TrendVerdict::GettingWorse: return "Getting worse";
    case TrendVerdict::NotEnoughData: break;
  }
  return "Not enough sessions yet for a trend";
}

}  // namespace tandem::display
