// The idle screen's profile step and the technician mode (SPEC §0, §9, §10) through button events
// and synthetic time: a gym member with next and start picks who they are and then the routine;
// a senior with one start button just presses start; the routine step goes back to "who are
// you?" when left alone; a take is started after a countdown, steps marked, stopped, saved.

#include <gtest/gtest.h>

#include "kiosk_machine_fixture.hpp"

namespace tandem::kiosk {
namespace {

using test::kS;
using test::press;

class Profiles : public test::MachineTest {
 protected:
  void SetUp() override {
    MachineTest::SetUp();
    m.setCalibrated(true);
  }
};

TEST_F(Profiles, WithNamedProfilesIdleAsksWhoFirstThenTheRoutine) {
  m.setProfiles(3, 0);  // guest, Ana, Ben
  ASSERT_EQ(m.state(), State::Idle);
  EXPECT_EQ(m.idleStep(), IdleStep::Profile);
  // next steps through the people, wrapping to the guest; the routine stays.
  EXPECT_TRUE(m.onButton(press(kS, Button::Next)).has(Action::NextProfile));
  EXPECT_EQ(m.profile(), 1u);
  EXPECT_EQ(m.selected(), 0u);
  m.onButton(press(2 * kS, Button::Next));
  m.onButton(press(3 * kS, Button::Next));
  EXPECT_EQ(m.profile(), 0u);
  m.onButton(press(4 * kS, Button::Next));  // Ana
  // start: "that's me", on to the routine; nothing starts yet.
  EXPECT_TRUE(m.onButton(press(5 * kS)).none());
  EXPECT_EQ(m.state(), State::Idle);
  EXPECT_EQ(m.idleStep(), IdleStep::Routine);
  // next now steps the routines, the person stays.
  const Actions a = m.onButton(press(6 * kS, Button::Next));
  EXPECT_TRUE(a.has(Action::NextRoutine));
  EXPECT_FALSE(a.has(Action::NextProfile));
  EXPECT_EQ(m.selected(), 1u);
  EXPECT_EQ(m.profile(), 1u);
  // start: go.
  m.onButton(press(7 * kS));
  EXPECT_EQ(m.state(), State::Countdown);
  EXPECT_EQ(m.profile(), 1u);
}

TEST_F(Profiles, WithOnlyAStartButtonStartGoesAtOnceAsTheLastPicked) {
  m.setNextButton(false);
  m.setProfiles(3, 2);  // Ben was picked last
  EXPECT_EQ(m.idleStep(), IdleStep::Routine);
  EXPECT_FALSE(m.profileStepOffered());
  m.onButton(press(kS));
  EXPECT_EQ(m.state(), State::Countdown);
  EXPECT_EQ(m.profile(), 2u);
}

TEST_F(Profiles, OnlyTheGuestOrOneRoutineSkipsTheStepThatOffersNoChoice) {
  // Only the guest: the idle screen is the routine list, as without profiles.
  EXPECT_EQ(m.idleStep(), IdleStep::Routine);
  EXPECT_TRUE(m.onButton(press(kS, Button::Next)).has(Action::NextRoutine));
  // One routine: "that's me" starts at once.
  KioskMachine one;
  one.configure(t, 2, 1, true);
  one.setCalibrated(true);
  one.setProfiles(2, 0);
  EXPECT_EQ(one.idleStep(), IdleStep::Profile);
  one.onButton(press(kS, Button::Next));
  one.onButton(press(2 * kS));
  EXPECT_EQ(one.state(), State::Countdown);
  EXPECT_EQ(one.profile(), 1u);
}

TEST_F(Profiles, TheRoutineStepAsksWhoAgainWhenLeftAloneAndAfterEachResult) {
  m.setProfiles(3, 0);
  m.onButton(press(kS, Button::Next));
  m.onButton(press(2 * kS));
  ASSERT_EQ(m.idleStep(), IdleStep::Routine);
  EXPECT_EQ(m.nextTimeoutUs(), 2 * kS + t.pickTimeoutUs);
  m.tick(2 * kS + t.pickTimeoutUs - 1);
  EXPECT_EQ(m.idleStep(), IdleStep::Routine);
  m.tick(2 * kS + t.pickTimeoutUs);
  EXPECT_EQ(m.idleStep(), IdleStep::Profile);
  EXPECT_EQ(m.profile(), 1u) << "the pick stays; only the question comes back";
  EXPECT_EQ(m.nextTimeoutUs(), std::numeric_limits<std::int64_t>::max());
  // Through a session: the result goes back to "who are you?" with the same person picked.
  std::int64_t now = 100 * kS;
  m.onButton(press(now));      // that's me
  m.onButton(press(now + 1));  // go
  ASSERT_EQ(m.state(), State::Countdown);
  now = m.enteredUs() + t.countdownUs;
  m.tick(now);
  ASSERT_EQ(m.state(), State::Session);
  m.onButton(press(now + 5 * kS));
  ASSERT_EQ(m.state(), State::Scoring);
  m.onSessionScored(now + 5 * kS + 1);
  ASSERT_EQ(m.state(), State::Result);
  m.onButton(press(now + 6 * kS));
  EXPECT_EQ(m.state(), State::Idle);
  EXPECT_EQ(m.idleStep(), IdleStep::Profile);
  EXPECT_EQ(m.profile(), 1u);
}

TEST_F(Profiles, ARosterArrivingOrShrinkingKeepsThePickInRangeAndTheStepRight) {
  EXPECT_EQ(m.idleStep(), IdleStep::Routine);
  m.setProfiles(4, 3);  // loaded after start: nobody pressed yet, so ask
  EXPECT_EQ(m.idleStep(), IdleStep::Profile);
  EXPECT_EQ(m.profile(), 3u);
  m.setProfiles(2, 3);
  EXPECT_EQ(m.profile(), 1u);
  m.setProfiles(1, 0);
  EXPECT_EQ(m.idleStep(), IdleStep::Routine);
}

TEST_F(Profiles, LongPressesKeepTheirMeaningOnBothSteps) {
  m.setProfiles(3, 0);
  m.onButton(press(kS, Button::Next, Press::Long));
  EXPECT_FALSE(m.feedbackNextSession());
  EXPECT_EQ(m.profile(), 0u);
  EXPECT_TRUE(m.onButton(press(2 * kS, Button::Start, Press::Long)).has(Action::BeginCalibration));
  EXPECT_EQ(m.state(), State::Calibrating);
}

TEST_F(Profiles, AMessageOverTheRoutineStepReturnsToIt) {
  m.setProfiles(3, 0);
  m.onButton(press(kS));
  ASSERT_EQ(m.idleStep(), IdleStep::Routine);
  m.onSensorLost(1, 2 * kS);
  ASSERT_EQ(m.state(), State::Message);
  m.onButton(press(3 * kS, Button::Next));
  EXPECT_EQ(m.state(), State::Idle);
  EXPECT_EQ(m.idleStep(), IdleStep::Routine);
}

class Technician : public test::MachineTest {
 protected:
  void SetUp() override {
    MachineTest::SetUp();
    m.setRecordingAvailable(true);
  }
};

TEST_F(Technician, LongCalibrateEntersAndAShortOneStillCalibrates) {
  EXPECT_TRUE(m.onButton(press(kS, Button::Calibrate)).has(Action::BeginCalibration));
  m.onButton(press(2 * kS));  // cancel
  ASSERT_EQ(m.state(), State::Idle);
  EXPECT_TRUE(m.onButton(press(3 * kS, Button::Calibrate, Press::Long)).none());
  EXPECT_EQ(m.state(), State::Technician);
  EXPECT_EQ(m.recordStep(), RecordStep::Ready);
  // next leaves.
  m.onButton(press(4 * kS, Button::Next));
  EXPECT_EQ(m.state(), State::Idle);
  // Without a folder for recordings there is no technician mode: long calibrate calibrates.
  KioskMachine plain;
  plain.configure(t, 2, 3, true);
  EXPECT_TRUE(
      plain.onButton(press(kS, Button::Calibrate, Press::Long)).has(Action::BeginCalibration));
}

TEST_F(Technician, StartCountsDownRecordsMarksStepsStopsAndSaves) {
  m.setCalibrated(true);
  m.onButton(press(kS, Button::Calibrate, Press::Long));
  EXPECT_TRUE(m.onButton(press(2 * kS)).none());
  EXPECT_EQ(m.recordStep(), RecordStep::Countdown);
  EXPECT_EQ(m.nextTimeoutUs(), 2 * kS + t.countdownUs);
  std::int64_t now = 2 * kS + t.countdownUs;
  EXPECT_TRUE(m.tick(now).has(Action::BeginRecording));
  EXPECT_EQ(m.recordStep(), RecordStep::Recording);
  EXPECT_EQ(m.nextTimeoutUs(), std::numeric_limits<std::int64_t>::max()) << "a take has no timeout";
  EXPECT_TRUE(m.onButton(press(now + 3 * kS, Button::Next)).has(Action::MarkStep));
  EXPECT_TRUE(m.onButton(press(now + 6 * kS, Button::Next)).has(Action::MarkStep));
  EXPECT_EQ(m.stepsMarked(), 2u);
  EXPECT_EQ(m.recordingElapsedUs(now + 7 * kS), 7 * kS);
  const Actions stop = m.onButton(press(now + 9 * kS));
  EXPECT_TRUE(stop.has(Action::EndRecording));
  EXPECT_EQ(m.recordStep(), RecordStep::Saving);
  EXPECT_TRUE(m.onButton(press(now + 9 * kS + 1)).none()) << "nothing to cancel while saving";
  m.onRecordingSaved(true, now + 10 * kS);
  EXPECT_EQ(m.recordStep(), RecordStep::Saved);
  m.tick(now + 10 * kS + t.resultShowUs);
  EXPECT_EQ(m.state(), State::Idle);
  EXPECT_EQ(m.sessionsCompleted(), 0u) << "a take is no session";
}

// A card that never answers the take's save: after the timeout the screen says the take failed
// (GiveUpSaving) and the kiosk goes back to its users; the late answer changes nothing.
TEST_F(Technician, ASaveThatDoesNotAnswerTimesOut) {
  m.setCalibrated(true);
  m.onButton(press(kS, Button::Calibrate, Press::Long));
  m.onButton(press(2 * kS));
  const std::int64_t now = 2 * kS + t.countdownUs;
  m.tick(now);
  ASSERT_TRUE(m.onButton(press(now + 5 * kS)).has(Action::EndRecording));
  ASSERT_EQ(m.recordStep(), RecordStep::Saving);
  EXPECT_EQ(m.nextTimeoutUs(), now + 5 * kS + t.savingTimeoutUs);
  EXPECT_TRUE(m.tick(now + 5 * kS + t.savingTimeoutUs - 1).none());
  const Actions a = m.tick(now + 5 * kS + t.savingTimeoutUs);
  EXPECT_TRUE(a.has(Action::GiveUpSaving));
  EXPECT_EQ(m.recordStep(), RecordStep::Failed);
  m.onRecordingSaved(true, now + 6 * kS + t.savingTimeoutUs);
  EXPECT_EQ(m.recordStep(), RecordStep::Failed);
  m.onButton(press(now + 7 * kS + t.savingTimeoutUs));
  EXPECT_EQ(m.state(), State::Idle);
}

TEST_F(Technician, UncalibratedStartCalibratesThenCountsDown) {
  m.onButton(press(kS, Button::Calibrate, Press::Long));
  EXPECT_TRUE(m.onButton(press(2 * kS)).has(Action::BeginCalibration));
  EXPECT_TRUE(m.recordAfterCalibration());
  m.onCalibrationCollected(3 * kS);
  m.onCalibrationSolved(true, 3 * kS);
  m.tick(3 * kS + t.calibratedShowUs);
  EXPECT_EQ(m.state(), State::Technician);
  EXPECT_EQ(m.recordStep(), RecordStep::Countdown);
  // A user's start after this is a session again, not a take.
  m.tick(3 * kS + t.calibratedShowUs + t.countdownUs);
  m.onButton(press(20 * kS, Button::Start, Press::Long));  // discard the take
  EXPECT_EQ(m.recordStep(), RecordStep::Ready);
  m.onButton(press(21 * kS, Button::Next));
  m.onButton(press(22 * kS, Button::Start, Press::Long));
  EXPECT_FALSE(m.recordAfterCalibration());
}

TEST_F(Technician, ALongStartDiscardsAFullStoreOrAllSensorsLostStopAndAFailureIsShown) {
  m.setCalibrated(true);
  m.onButton(press(kS, Button::Calibrate, Press::Long));
  m.onButton(press(2 * kS));
  std::int64_t now = 2 * kS + t.countdownUs;
  m.tick(now);
  const Actions discard = m.onButton(press(now + kS, Button::Start, Press::Long));
  EXPECT_TRUE(discard.has(Action::CancelRecording));
  EXPECT_EQ(m.recordStep(), RecordStep::Ready);
  // Full storage stops the take.
  m.onButton(press(now + 2 * kS));
  m.tick(now + 2 * kS + t.countdownUs);
  ASSERT_EQ(m.recordStep(), RecordStep::Recording);
  EXPECT_TRUE(m.onRecordingFull(now + 3 * kS + t.countdownUs).has(Action::EndRecording));
  m.onRecordingSaved(false, now + 4 * kS + t.countdownUs);
  EXPECT_EQ(m.recordStep(), RecordStep::Failed);
  m.onButton(press(now + 5 * kS + t.countdownUs, Button::Next));
  EXPECT_EQ(m.state(), State::Idle);
  // One sensor lost keeps recording with the other; both lost stop and keep the take.
  m.onButton(press(100 * kS, Button::Calibrate, Press::Long));
  m.onButton(press(101 * kS));
  m.tick(101 * kS + t.countdownUs);
  ASSERT_EQ(m.recordStep(), RecordStep::Recording);
  EXPECT_TRUE(m.onSensorLost(1, 105 * kS).none());
  EXPECT_EQ(m.recordStep(), RecordStep::Recording);
  EXPECT_TRUE(m.onSensorLost(0, 106 * kS).has(Action::EndRecording));
  EXPECT_EQ(m.recordStep(), RecordStep::Saving);
}

TEST_F(Technician, ReadyLeftAloneGoesBackToIdle) {
  m.onButton(press(kS, Button::Calibrate, Press::Long));
  EXPECT_EQ(m.nextTimeoutUs(), kS + t.technicianIdleUs);
  m.tick(kS + t.technicianIdleUs);
  EXPECT_EQ(m.state(), State::Idle);
}

}  // namespace
}  // namespace tandem::kiosk
