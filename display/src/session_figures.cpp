#include "session_figures.hpp"

#include <cmath>

#include "display/renderer.hpp"
#include "display/skeleton_view.hpp"

namespace tandem::display {
namespace {

// Opaque mixes with the background, so that overlapping parts do not add up to brighter patches.
Rgba over(Rgba background, Rgba c, float t) {
  return {background.r + (c.r - background.r) * t, background.g + (c.g - background.g) * t,
          background.b + (c.b - background.b) * t, 1};
}

constexpr Rgba kShadow = hex(0x050a14);

std::array<Rgba, kLimbCount> expertColours(const Skeleton& s, Rgba colour) {
  std::array<Rgba, kLimbCount> c{};
  for (std::size_t k = 0; k < kLimbCount; ++k) {
    const bool noData = s.state[limbChild(k)] == TrackingState::NotTracked ||
                        s.state[limbParent(k)] == TrackingState::NotTracked;
    c[k] = noData ? Rgba{kUngradedGrey.r, kUngradedGrey.g, kUngradedGrey.b, 1} : colour;
  }
  return c;
}

}  // namespace

namespace {

// One stage for both, so that the expert is seen at the user's scale and from the same angle.
Stage sessionStage(const SessionFigures& f) noexcept {
  return stageOf(f.screen.user, f.beside || f.ghost ? &f.screen.expert : nullptr);
}

}  // namespace

SessionCameras sessionCameras(const SessionFigures& f) noexcept {
  const Stage stage = sessionStage(f);
  const float yaw = std::isfinite(f.screen.viewYawDeg) ? f.screen.viewYawDeg : kThreeQuarterYawDeg;
  const Camera user = stageCamera(stage, f.layout.user, yaw);
  return {user, f.beside ? stageCamera(stage, f.layout.expert, yaw) : user};
}

void drawSessionFigures3d(Renderer& r, const SessionFigures& f) noexcept {
  const SessionScreen& s = f.screen;
  const SessionLayout& l = f.layout;
  const Stage stage = sessionStage(f);
  const SessionCameras cameras = sessionCameras(f);
  const Rgba grid = over(theme::kBackground, theme::kTextDim, 0.22f);
  const FigureStyle user{f.userColours, theme::kOutline, true, theme::kOutline};
  if (f.beside) {
    r.text(l.userLabel, "You", TextSize::Body, theme::kTextDim, Align::Centre);
    r.text(l.expertLabel, "Expert", TextSize::Body, theme::kTextDim, Align::Centre);
    r.roundedRect(l.expert, 20 * f.u, theme::kPanel);
    const Camera& ce = cameras.expert;
    drawFloor(r, ce, stage, over(theme::kPanel, theme::kTextDim, 0.22f));
    drawShadow(r, ce, stage, s.expert, over(theme::kPanel, kShadow, 0.7f));
    const auto ec = expertColours(s.expert, theme::kExpert);
    drawFigure(r, ce, s.expert, {ec, theme::kExpert});
    const Camera& cu = cameras.user;
    drawFloor(r, cu, stage, grid);
    drawShadow(r, cu, stage, s.user, kShadow);
    drawFigure(r, cu, s.user, user);
    return;
  }
  const Camera& c = cameras.user;
  drawFloor(r, c, stage, grid);
  if (f.ghost) {
    r.text(l.userLabel, "You, and the expert behind you", TextSize::Body, theme::kTextDim, Align::Centre);
    drawShadow(r, c, stage, s.expert, kShadow);
  }
  drawShadow(r, c, stage, s.user, kShadow);
  if (f.ghost) {
    const Rgba ghost = over(theme::kBackground, theme::kExpert, 0.38f);
    const auto gc = expertColours(s.expert, ghost);
    drawFigure(r, c, s.expert, {gc, ghost});
  }
  drawFigure(r, c, s.user, user);
}

Camera errorPoseCamera(Rect box, const ResultScreen& s) noexcept {
  const float yaw = std::isfinite(s.errorYawDeg) ? s.errorYawDeg : kThreeQuarterYawDeg;
  // The stage holds the arms overhead (stageOf()); a margin inside the panel's rounded corners.
  const float m = 0.04f * box.h;
  return stageCamera(stageOf(s.errorUser, &s.errorExpert), {box.x + m, box.y + m, box.w - 2 * m, box.h - 2 * m},
                     yaw);
}

void drawErrorPose(Renderer& r, Rect box, const ResultScreen& s, float u) noexcept {
  constexpr Rgba kErrorLimb = hex(0xff6b6b);
  r.roundedRect(box, 20 * u, theme::kPanel);
  const Stage stage = stageOf(s.errorUser, &s.errorExpert);
  const Camera c = errorPoseCamera(box, s);
  drawFloor(r, c, stage, over(theme::kPanel, theme::kTextDim, 0.22f));
  drawShadow(r, c, stage, s.errorExpert, over(theme::kPanel, kShadow, 0.7f));
  drawShadow(r, c, stage, s.errorUser, over(theme::kPanel, kShadow, 0.7f));
  const Rgba ghost = over(theme::kPanel, theme::kExpert, 0.45f);
  const auto gc = expertColours(s.errorExpert, ghost);
  drawFigure(r, c, s.errorExpert, {gc, ghost});
  const Rgba body = over(theme::kPanel, theme::kTextDim, 0.8f);
  auto uc = expertColours(s.errorUser, body);
  const auto mark = [&](std::size_t limb) {
    if (limb >= kLimbCount) return;
    uc[limb] = kErrorLimb;
    // A limb named for its arm or leg: the rest of that arm or leg below it too.
    const bool chainTop = limb == 4 || limb == 8 || limb == 12 || limb == 16;
    if (chainTop) uc[limb + 1] = uc[limb + 2] = kErrorLimb;
  };
  mark(s.errorLimb);
  if (s.errorBothSides) {
    std::size_t m = s.errorLimb;
    if (m >= 3 && m <= 6) m += 4;
    else if (m >= 7 && m <= 10) m -= 4;
    else if (m >= 11 && m <= 14) m += 4;
    else if (m >= 15 && m < kLimbCount) m -= 4;
    mark(m);
  }
  drawFigure(r, c, s.errorUser, {uc, body, true, theme::kOutline});
}

}  // namespace tandem::display
