#include "display/layout.hpp"

#include <algorithm>
#include <limits>

namespace tandem::display {

SessionLayout sessionLayout(Size frame, bool expertBeside) {
  const auto w = static_cast<float>(frame.width);
  const auto h = static_cast<float>(frame.height);
  const float m = 0.03f * h;  // outer margin
  SessionLayout l;
  l.caption = {m, m, w - 2 * m, 0.13f * h};
  const float top = l.caption.y + l.caption.h + 0.01f * h;
  const float labelH = 0.07f * h;
  const float figureH = 0.76f * h - top - labelH;
  const float legendW = 0.05f * w;
  const float figuresW = w - 2 * m - legendW - m;
  if (expertBeside) {
    const float userW = figuresW * 0.58f;
    l.user = {m, top + labelH, userW, figureH};
    l.expert = {m + userW + m, top + labelH, figuresW - userW - m, figureH};
  } else {
    l.user = {m, top + labelH, figuresW, figureH};
    l.expert = l.user;
  }
  l.userLabel = {l.user.x, top, l.user.w, labelH};
  l.expertLabel = {l.expert.x, top, l.expert.w, labelH};
  l.legend = {w - m - legendW, top + labelH, legendW, figureH};
  l.worstLimb = {m, 0.78f * h, w - 2 * m, 0.09f * h};
  l.progress = {m, 0.90f * h, w - 2 * m, 0.06f * h};
  const float repetitionsW = 0.16f * w;
  l.repetitions = {w - m - repetitionsW, 0.88f * h, repetitionsW, 0.10f * h};
  return l;
}

ResultLayout resultLayout(Size frame, bool errorPose) {
  const auto w = static_cast<float>(frame.width);
  const auto h = static_cast<float>(frame.height);
  const float u = h / 720.0f, m = 30 * u;
  const float colW = w * 0.42f;  // the left column: score, advice, steps
  ResultLayout l;
  l.chart = {m + colW + m, 150 * u, w - colW - 3 * m, h - 330 * u};
  if (errorPose) {
    l.pose = {l.chart.x, 100 * u, l.chart.w, 330 * u};
    l.poseLabel = {l.pose.x, l.pose.y - 40 * u, l.pose.w, 40 * u};
    l.chart = {l.chart.x, 490 * u, l.chart.w, h - 620 * u};
  }
  l.chartLabel = {l.chart.x, l.chart.y - 44 * u, l.chart.w, 40 * u};
  l.verdict = {l.chart.x, l.chart.y + l.chart.h + 24 * u, l.chart.w, 100 * u};
  return l;
}

Extent extentOf(const Skeleton& s) {
  const bool anyTracked = std::ranges::any_of(s.state, [](TrackingState t) {
    return t != TrackingState::NotTracked;
  });
  Extent e{std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest(),
           std::numeric_limits<float>::max(), std::numeric_limits<float>::lowest()};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (anyTracked && s.state[j] == TrackingState::NotTracked) continue;
    e.minX = std::min(e.minX, s.position[j].x());
    e.maxX = std::max(e.maxX, s.position[j].x());
    e.minY = std::min(e.minY, s.position[j].y());
    e.maxY = std::max(e.maxY, s.position[j].y());
  }
  // Never smaller than a small person, so that a collapsed skeleton is not blown up.
  const auto grow = [](float& lo, float& hi, float least) {
    if (hi - lo < least) {
      const float c = (lo + hi) / 2;
      lo = c - least / 2;
      hi = c + least / 2;
    }
  };
  grow(e.minX, e.maxX, 0.6f);
  grow(e.minY, e.maxY, 1.0f);
  return e;
}

Extent merged(const Extent& a, const Extent& b) {
  return {std::min(a.minX, b.minX), std::max(a.maxX, b.maxX), std::min(a.minY, b.minY),
          std::max(a.maxY, b.maxY)};
}

namespace {
// Room around the joints: the head disc reaches ~0.12 m above the Head joint, limbs are ~0.09 m
// thick.
constexpr float kPadMetres = 0.14f;
}  // namespace

float scaleToFit(const Extent& e, Rect box) {
  const float wm = e.maxX - e.minX + 2 * kPadMetres;
  const float hm = e.maxY - e.minY + 2 * kPadMetres;
  return std::max(1.0f, std::min(box.w / wm, box.h / hm));
}

SkeletonFit fitExtent(const Extent& e, Rect box, float scale) {
  const Point c = box.centre();
  const float cx = (e.minX + e.maxX) / 2;
  const float cy = (e.minY + e.maxY) / 2;
  return {scale, {c.x - scale * cx, c.y + scale * cy}};
}

float limbRadius(const SkeletonFit& fit) { return std::max(3.0f, 0.045f * fit.scale); }

}  // namespace tandem::display
