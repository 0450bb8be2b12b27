// The long press of start that mutes the spoken cues for one session (SPEC §10): in the countdown
// and the session it mutes and changes nothing else; a short press still ends the session; the
// next session speaks again.

#include <gtest/gtest.h>

#include "kiosk/kiosk_machine.hpp"

namespace tandem::kiosk {
namespace {

constexpr std::int64_t kS = 1'000'000;

ButtonEvent press(std::int64_t t, Press p = Press::Short) {
  return {Button::Start, p, t};
}

TEST(KioskMute, ALongStartPressMutesTheSessionAndAShortOneStillEndsIt) {
  KioskMachine m;
  Timings t;
  m.configure(t, 1, 1, true);
  m.setRoutineLength(30 * kS);
  m.setCalibrated(true);
  std::int64_t now = kS;
  m.onButton(press(now));
  ASSERT_EQ(m.state(), State::Countdown);
  EXPECT_FALSE(m.speechMuted());
  now += t.countdownUs;
  m.tick(now);
  ASSERT_EQ(m.state(), State::Session);
  EXPECT_TRUE(m.onButton(press(now + kS, Press::Long)).none());
  EXPECT_EQ(m.state(), State::Session) << "a long press does not end the session";
  EXPECT_TRUE(m.speechMuted());
  EXPECT_TRUE(m.speechMutedRecently(now + kS + t.noticeShowUs - 1)) << "the screen says so";
  EXPECT_FALSE(m.speechMutedRecently(now + kS + t.noticeShowUs));
  EXPECT_TRUE(m.onButton(press(now + 3 * kS)).has(Action::EndSession));
  m.onSessionScored(now + 4 * kS);
  ASSERT_EQ(m.state(), State::Result);
  m.onButton(press(now + 5 * kS));  // back to idle
  ASSERT_EQ(m.state(), State::Idle);
  m.onButton(press(now + 6 * kS));
  ASSERT_EQ(m.state(), State::Countdown);
  EXPECT_FALSE(m.speechMuted()) << "one session only";
  // Muted in the countdown: the countdown goes on, and the session begins muted.
  EXPECT_TRUE(m.onButton(press(now + 7 * kS, Press::Long)).none());
  EXPECT_EQ(m.state(), State::Countdown);
  m.tick(now + 6 * kS + t.countdownUs);
  ASSERT_EQ(m.state(), State::Session);
  EXPECT_TRUE(m.speechMuted());
}

}  // namespace
}  // namespace tandem::kiosk
