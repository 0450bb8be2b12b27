// The session and result screens keep their figures inside their panels and off their labels, at
// 1280x720 and 800x480, whatever the arms do (raised overhead as in a press, out sideways,
// forward), from every angle the view turns to, and with an expert taller or shorter than the
// user; the session's text rows do not run into each other. Geometry only, with the cameras the
// screens draw with (session_figures.hpp); the text's widths need the renderer's font (skipped,
// saying why, where EGL cannot be initialised).

#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "display/layout.hpp"
#include "display/offscreen_backend.hpp"
#include "display/renderer.hpp"
#include "display/samples.hpp"
#include "display/skeleton_view.hpp"
#include "display/view_angle.hpp"
#include "session_figures.hpp"
#include "tier_skip.hpp"

namespace tandem::display {
namespace {

constexpr Size kSizes[] = {{1280, 720}, {800, 480}};
constexpr float kYaws[] = {-kMaxViewYawDeg, -kThreeQuarterYawDeg, -kMinViewYawDeg,
                           kMinViewYawDeg,  kThreeQuarterYawDeg,  kMaxViewYawDeg};

bool intersects(const Rect& a, const Rect& b) {
  return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

bool inside(const Rect& inner, const Rect& outer) {
  constexpr float kTolerancePx = 0.5f;
  return inner.x >= outer.x - kTolerancePx && inner.y >= outer.y - kTolerancePx &&
         inner.x + inner.w <= outer.x + outer.w + kTolerancePx &&
         inner.y + inner.h <= outer.y + outer.h + kTolerancePx;
}

std::string describe(const Rect& r) {
  return "(" + std::to_string(r.x) + ", " + std::to_string(r.y) + ") " + std::to_string(r.w) + "x" +
         std::to_string(r.h);
}

// The arms straight forward at shoulder height (toward the sensor, -z), the rest standing.
Skeleton armsForward(float height) {
  Skeleton s = samplePose(0, 0, 0, height);
  for (const auto& [sh, el, wr, hd] : {std::array{Joint::ShoulderLeft, Joint::ElbowLeft, Joint::WristLeft, Joint::HandLeft},
                                std::array{Joint::ShoulderRight, Joint::ElbowRight, Joint::WristRight,
                                           Joint::HandRight}}) {
    const Skeleton hanging = s;
    const Vec3 shoulder = hanging[index(sh)];
    float along = 0;
    for (const auto& [from, to] : {std::pair{sh, el}, std::pair{el, wr}, std::pair{wr, hd}}) {
      along += (hanging[index(to)] - hanging[index(from)]).norm();
      s[index(to)] = shoulder + Vec3(0, 0, -along);
    }
  }
  return s;
}

struct Pose {
  const char* name;
  Skeleton skeleton;
};

// The raised and reaching poses, at a small and a tall stature.
std::vector<Pose> reachingPoses(float height) {
  return {{"arms overhead", samplePose(180, 180, 0, height)},
          {"arms overhead, knees bent", samplePose(170, 170, 30, height)},
          {"arms out sideways", samplePose(90, 90, 0, height)},
          {"arms forward", armsForward(height)},
          {"one arm up, one out", samplePose(180, 90, 0, height)}};
}

// Every rectangle of the session screen that holds words.
std::vector<std::pair<const char*, Rect>> sessionLabels(const SessionLayout& l, bool beside) {
  std::vector<std::pair<const char*, Rect>> out = {
      {"caption", l.caption}, {"user label", l.userLabel}, {"cue", l.worstLimb},
      {"progress", l.progress}, {"repetitions", l.repetitions}, {"legend", l.legend}};
  if (beside) out.emplace_back("expert label", l.expertLabel);
  return out;
}

TEST(ScreenBounds, SessionFiguresStayInTheirPanelsAndOffEveryLabelWhateverTheArmsDo) {
  for (const Size size : kSizes) {
    const float u = static_cast<float>(size.height) / 720.0f;
    for (const bool beside : {true, false}) {
      const SessionLayout l = sessionLayout(size, beside);
      const auto labels = sessionLabels(l, beside);
      // A short user beside a tall expert and the other way round: one stage for both.
      for (const auto& [userH, expertH] : {std::pair{1.55f, 1.95f}, std::pair{1.95f, 1.55f}, std::pair{1.75f, 1.75f}}) {
        for (const Pose& userPose : reachingPoses(userH)) {
          for (const Pose& expertPose : reachingPoses(expertH)) {
            for (const float yaw : kYaws) {
              SessionScreen s;
              s.user = userPose.skeleton;
              s.expert = expertPose.skeleton;
              s.viewYawDeg = yaw;
              const std::array<Rgba, kLimbCount> colours{};
              const SessionFigures f{s, l, colours, beside, !beside, u};
              const SessionCameras c = sessionCameras(f);
              const Rect ub = figureBounds(c.user, s.user);
              const Rect eb = figureBounds(c.expert, s.expert);
              const std::string what = std::to_string(size.width) + "x" + std::to_string(size.height) +
                                       (beside ? " beside" : " ghost") + ", user " + userPose.name + " (" +
                                       std::to_string(userH) + " m), expert " + expertPose.name + " (" +
                                       std::to_string(expertH) + " m), yaw " + std::to_string(yaw);
              ASSERT_TRUE(inside(ub, l.user)) << what << ": user " << describe(ub) << " out of " << describe(l.user);
              ASSERT_TRUE(inside(eb, l.expert))
                  << what << ": expert " << describe(eb) << " out of " << describe(l.expert);
              for (const auto& [name, box] : labels) {
                ASSERT_FALSE(intersects(ub, box)) << what << ": the user's figure covers the " << name;
                ASSERT_FALSE(intersects(eb, box)) << what << ": the expert's figure covers the " << name;
              }
            }
          }
        }
      }
    }
  }
}

// The former stage (feet to 1.12 statures) let a press's raised arms run out of the expert's
// panel into "Expert": the figure fills its panel's height still, not a shrunken corner of it.
TEST(ScreenBounds, TheRaisedArmsFitWithoutShrinkingTheFigureAway) {
  for (const Size size : kSizes) {
    const SessionLayout l = sessionLayout(size, true);
    SessionScreen s;
    s.user = samplePose(180, 180);
    s.expert = samplePose(180, 180);
    const std::array<Rgba, kLimbCount> colours{};
    const SessionFigures f{s, l, colours, true, false, static_cast<float>(size.height) / 720.0f};
    const Rect eb = figureBounds(sessionCameras(f).expert, s.expert);
    EXPECT_GT(eb.h, 0.78f * l.expert.h) << "the raised figure " << describe(eb) << " in " << describe(l.expert);
  }
}

TEST(ScreenBounds, TheResultsErrorPoseStaysInItsPanelAndOffItsLabels) {
  for (const Size size : kSizes) {
    const ResultLayout l = resultLayout(size, true);
    EXPECT_FALSE(intersects(l.poseLabel, l.pose));
    EXPECT_FALSE(intersects(l.pose, l.chartLabel));
    EXPECT_FALSE(intersects(l.chartLabel, l.chart));
    EXPECT_FALSE(intersects(l.chart, l.verdict));
    EXPECT_LE(l.verdict.y + l.verdict.h, static_cast<float>(size.height) + 0.5f);
    for (const auto& [userH, expertH] : {std::pair{1.55f, 1.95f}, std::pair{1.95f, 1.55f}}) {
      for (const Pose& pose : reachingPoses(userH)) {
        for (const float yaw : kYaws) {
          ResultScreen s;
          s.showErrorPose = true;
          s.errorUser = pose.skeleton;
          s.errorExpert = samplePose(180, 180, 0, expertH);
          s.errorYawDeg = yaw;
          const Camera c = errorPoseCamera(l.pose, s);
          for (const Skeleton* k : {&s.errorUser, &s.errorExpert}) {
            const Rect b = figureBounds(c, *k);
            const std::string what = std::to_string(size.width) + "x" + std::to_string(size.height) + ", " +
                                     pose.name + ", yaw " + std::to_string(yaw);
            ASSERT_TRUE(inside(b, l.pose)) << what << ": " << describe(b) << " out of " << describe(l.pose);
            ASSERT_FALSE(intersects(b, l.poseLabel)) << what;
          }
        }
      }
    }
  }
}

// figureBounds() is what drawFigure() covers: every pixel the figure lights lies inside it.
TEST(ScreenBounds, TheBoundsHoldEveryDrawnPixel) {
  constexpr Size kSize{640, 360};
  auto b = OffscreenBackend::create(kSize);
  if (!b) TANDEM_SKIP_OR_FAIL("display", "no off-screen EGL here, the drawn bounds not checked: " << b.error().message);
  auto r = Renderer::create(kSize);
  ASSERT_TRUE(r) << r.error().message;
  const Skeleton s = samplePose(180, 90, 20);
  const Stage stage = stageOf(s, nullptr);
  const Camera c = stageCamera(stage, {100, 40, 300, 280}, kThreeQuarterYawDeg);
  const std::array<Rgba, kLimbCount> white = [] {
    std::array<Rgba, kLimbCount> w{};
    w.fill(Rgba{1, 1, 1, 1});
    return w;
  }();
  ASSERT_TRUE((*b)->beginFrame());
  (*r)->begin(kSize, Rgba{0, 0, 0, 1});
  drawFigure(**r, c, s, {white, Rgba{1, 1, 1, 1}, true, Rgba{1, 0, 0, 1}});
  (*r)->end();
  ASSERT_TRUE((*b)->present());
  std::vector<std::uint8_t> px;
  (*b)->readPixels(px);
  const Rect bounds = figureBounds(c, s);
  std::size_t lit = 0, outside = 0;
  for (int y = 0; y < kSize.height; ++y) {
    for (int x = 0; x < kSize.width; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(kSize.width) +
                             static_cast<std::size_t>(x)) * 4;
      if (px[i] + px[i + 1] + px[i + 2] < 30) continue;
      ++lit;
      const Point p{static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f};
      const bool in = p.x >= bounds.x - 1 && p.x <= bounds.x + bounds.w + 1 && p.y >= bounds.y - 1 &&
                      p.y <= bounds.y + bounds.h + 1;
      outside += in ? 0 : 1;
    }
  }
  EXPECT_GT(lit, 2000u) << "the figure is drawn";
  EXPECT_EQ(outside, 0u) << "pixels of the figure outside " << describe(bounds);
}

// The top row holds the routine's name on the left and the step's score (or a notice) on the
// right; the cue and the repetitions share the bottom. Neither pair may meet at either size.
TEST(ScreenBounds, TheSessionsTextRowsDoNotRunIntoEachOther) {
  for (const Size size : kSizes) {
    auto b = OffscreenBackend::create(size);
    if (!b) TANDEM_SKIP_OR_FAIL("display", "no off-screen EGL here, the text not measured: " << b.error().message);
    auto r = Renderer::create(size);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_TRUE((*b)->beginFrame());
    (*r)->begin(size, theme::kBackground);  // the text's scale follows the frame
    const SessionLayout l = sessionLayout(size, true);
    const float name = (*r)->textWidth("Tai Chi: parting the wild horse's mane", TextSize::Small);
    const float score = (*r)->textWidth("This step: 100", TextSize::Body);
    EXPECT_LT(name + score, l.caption.w) << size.width << "x" << size.height << ": the top row";
    const float notice = (*r)->textWidth("Sensor 2 lost: going on with sensor 1", TextSize::Body);
    const float shortName = (*r)->textWidth("Vertical press", TextSize::Small);
    EXPECT_LT(shortName + notice, l.caption.w) << size.width << "x" << size.height << ": a notice";
    EXPECT_FALSE(intersects(l.worstLimb, l.repetitions)) << "the cue runs into the count";
    EXPECT_FALSE(intersects(l.worstLimb, l.progress));
    EXPECT_FALSE(intersects(l.userLabel, l.caption));
    EXPECT_FALSE(intersects(l.expertLabel, l.caption));
    (*r)->end();
    EXPECT_TRUE((*b)->present());
  }
}

}  // namespace
}  // namespace tandem::display
