// Button logic (SPEC §10) on synthetic edges: debounce, short and long presses.

#include <gtest/gtest.h>

#include <vector>

#include "core/buttons.hpp"

namespace tandem {
namespace {

constexpr std::int64_t ms = 1000;

std::vector<ButtonEvent> drain(ButtonLogic& l) {
  std::vector<ButtonEvent> out;
  ButtonEvent e;
  while (l.pop(e)) out.push_back(e);
  return out;
}

// Edges, then ticks every 10 ms up to endMs, as the loop would.
std::vector<ButtonEvent> run(std::vector<ButtonEdge> edges, std::int64_t endMs,
                             ButtonTiming t = {30 * ms, 1500 * ms}) {
  ButtonLogic l(t);
  std::size_t next = 0;
  for (std::int64_t now = 0; now <= endMs * ms; now += 10 * ms) {
    while (next < edges.size() && edges[next].timeUs <= now) l.push(edges[next++]);
    l.tick(now);
  }
  return drain(l);
}

ButtonEdge down(std::int64_t tMs, Button b = Button::Start) {
  return {b, true, tMs * ms};
}
ButtonEdge up(std::int64_t tMs, Button b = Button::Start) {
  return {b, false, tMs * ms};
}
ButtonEdge downUs(std::int64_t tUs) {
  return {Button::Start, true, tUs};
}
ButtonEdge upUs(std::int64_t tUs) {
  return {Button::Start, false, tUs};
}

TEST(ButtonLogic, ACleanPressIsOneShortPressAtItsRelease) {
  const auto ev = run({down(100), up(300)}, 600);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].button, Button::Start);
  EXPECT_EQ(ev[0].kind, PressKind::Short);
  EXPECT_EQ(ev[0].timeUs, 300 * ms);
}

TEST(ButtonLogic, ContactBounceIsOnePress) {
  const auto ev = run({downUs(100'000), upUs(101'000), downUs(102'500), upUs(104'000),
                       downUs(105'000), upUs(400'000), downUs(401'000), upUs(403'000)},
                      800);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, PressKind::Short);
  EXPECT_EQ(ev[0].timeUs, 403'000);  // the release that held
}

TEST(ButtonLogic, AGlitchShorterThanTheDebounceIsNoPress) {
  EXPECT_TRUE(run({down(100), up(120)}, 600).empty());
  EXPECT_TRUE(run({down(100), up(129)}, 600).empty());
  EXPECT_EQ(run({down(100), up(131)}, 600).size(), 1u);
}

TEST(ButtonLogic, ABounceDuringAHoldDoesNotEndThePress) {
  const auto ev = run({down(0), up(500), down(505), up(700)}, 1000);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].timeUs, 700 * ms);
}

TEST(ButtonLogic, ALongPressIsReportedWhileHeldAndItsReleaseReportsNothing) {
  ButtonLogic l({30 * ms, 1500 * ms});
  l.push(down(0));
  l.tick(1490 * ms);
  EXPECT_TRUE(drain(l).empty());
  EXPECT_TRUE(l.held(Button::Start));
  l.tick(1500 * ms);
  const auto ev = drain(l);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, PressKind::Long);
  EXPECT_EQ(ev[0].timeUs, 1500 * ms);
  l.push(up(3000));
  l.tick(3100 * ms);
  EXPECT_TRUE(drain(l).empty());
  EXPECT_FALSE(l.held(Button::Start));
}

TEST(ButtonLogic, JustUnderTheLongPressTimeIsShort) {
  const auto ev = run({down(0), up(1499)}, 2000);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, PressKind::Short);
}

TEST(ButtonLogic, AReleaseWithinTheDebounceAtTheThresholdIsNotLong) {
  // Released at 1490 ms; an edge at 1505 ms arrives before that release has settled.
  ButtonLogic l({30 * ms, 1500 * ms});
  l.push(down(0));
  l.tick(100 * ms);
  l.push(up(1490));
  l.push(up(1505));
  l.tick(1600 * ms);
  const auto ev = drain(l);
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, PressKind::Short);
}

TEST(ButtonLogic, EdgesWithoutTicksStillClassify) {
  // A backend that reports a whole press at once (standard input): no tick in between.
  ButtonLogic l({30 * ms, 1500 * ms});
  l.push(down(0));
  l.push(up(1600));
  l.tick(1700 * ms);
  l.push(down(2000));
  l.push(up(2031));
  l.tick(2100 * ms);
  const auto ev = drain(l);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].kind, PressKind::Long);
  EXPECT_EQ(ev[0].timeUs, 1500 * ms);
  EXPECT_EQ(ev[1].kind, PressKind::Short);
}

TEST(ButtonLogic, ButtonsAreIndependent) {
  const auto ev = run({down(0, Button::Start), down(100, Button::Next), up(200, Button::Next),
                       up(1800, Button::Start)},
                      2000);
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].button, Button::Next);
  EXPECT_EQ(ev[0].kind, PressKind::Short);
  EXPECT_EQ(ev[1].button, Button::Start);
  EXPECT_EQ(ev[1].kind, PressKind::Long);
}

TEST(ButtonLogic, AFullQueueCountsWhatItDrops) {
  ButtonLogic l({0, 1500 * ms});
  for (int k = 0; k < 20; ++k) {
    l.push(down(10 * k));
    l.push(up(10 * k + 5));
  }
  l.tick(1000 * ms);
  EXPECT_EQ(drain(l).size(), 16u);
  EXPECT_EQ(l.dropped(), 4u);
}

}  // namespace
}  // namespace tandem
