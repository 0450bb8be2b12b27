// The kiosk's states and buttons (SPEC §10) through button events and synthetic time: every
// state's transitions, short and long presses, the optional buttons, sensors lost and back.

#include <gtest/gtest.h>

#include <limits>

#include "kiosk_machine_fixture.hpp"

namespace tandem::kiosk {
namespace {

using test::kS;
using test::press;

class Kiosk : public test::MachineTest {
 protected:
  // Through calibration to its result.
  void calibrate(std::int64_t& now, bool ok) {
    ASSERT_EQ(m.state(), State::Calibrating);
    now += kS;
    EXPECT_TRUE(m.onCalibrationCollected(now).has(Action::SolveCalibration));
    EXPECT_EQ(m.calibrationStep(), CalibrationStep::Solving);
    m.onCalibrationSolved(ok, now);
  }
};

TEST_F(Kiosk, StartWhenUncalibratedCalibratesThenCountsDownThenRunsTheSession) {
  std::int64_t now = kS;
  const Actions a = m.onButton(press(now));
  EXPECT_TRUE(a.has(Action::BeginCalibration));
  EXPECT_TRUE(m.sessionAfterCalibration());
  calibrate(now, true);
  EXPECT_EQ(m.calibrationStep(), CalibrationStep::Succeeded);
  EXPECT_TRUE(m.calibrated());
  EXPECT_TRUE(m.tick(now + t.calibratedShowUs - 1).none());
  now += t.calibratedShowUs;
  m.tick(now);
  EXPECT_EQ(m.state(), State::Countdown);
  EXPECT_EQ(m.countdownSecondsLeft(now), 3);
  EXPECT_EQ(m.countdownSecondsLeft(now + 2'500'000), 1);
  now += t.countdownUs;
  EXPECT_TRUE(m.tick(now).has(Action::BeginSession));
  EXPECT_EQ(m.state(), State::Session);
  // The routine's end plus the grace closes it.
  EXPECT_TRUE(m.tick(now + 10 * kS + t.graceUs - 1).none());
  const Actions end = m.tick(now + 10 * kS + t.graceUs);
  EXPECT_TRUE(end.has(Action::EndSession));
  // Scored off the loop: presses and time change nothing until the loop says it is done.
  EXPECT_EQ(m.state(), State::Scoring);
  EXPECT_TRUE(m.onButton(press(now + 11 * kS + t.graceUs)).none());
  EXPECT_TRUE(m.tick(now + 60 * kS).none());
  EXPECT_EQ(m.state(), State::Scoring);
  m.onSessionScored(now + 61 * kS);
  EXPECT_EQ(m.state(), State::Result);
  EXPECT_EQ(m.sessionsCompleted(), 1u);
  // The result goes back to idle by itself.
  m.tick(m.enteredUs() + t.resultShowUs);
  EXPECT_EQ(m.state(), State::Idle);
}

TEST_F(Kiosk, TheCountdownWaitsForTheGraderBeforeTheSessionBegins) {
  m.setCalibrated(true);
  m.onButton(press(kS));
  ASSERT_EQ(m.state(), State::Countdown);
  m.setGraderReady(false);  // a routine's hold search still runs off the loop
  EXPECT_EQ(m.nextTimeoutUs(), std::numeric_limits<std::int64_t>::max());
  EXPECT_TRUE(m.tick(kS + t.countdownUs).none());
  EXPECT_EQ(m.state(), State::Countdown);
  m.setGraderReady(true);
  EXPECT_TRUE(m.tick(kS + t.countdownUs + 1).has(Action::BeginSession));
  EXPECT_EQ(m.state(), State::Session);
}

TEST_F(Kiosk, AnUnpluggedButtonIsSaidOutsideASessionOnly) {
  m.onInputLost(0, kS);
  EXPECT_EQ(m.state(), State::Message);
  EXPECT_EQ(m.messageTopic(), MessageTopic::ButtonsLost);
  m.onInputBack(0, 2 * kS);
  EXPECT_EQ(m.messageTopic(), MessageTopic::ButtonsBack);
  m.tick(2 * kS + t.messageShowUs);
  EXPECT_EQ(m.state(), State::Idle);
  m.setCalibrated(true);
  m.onButton(press(10 * kS));
  m.tick(10 * kS + t.countdownUs);
  ASSERT_EQ(m.state(), State::Session);
  EXPECT_TRUE(m.onInputLost(0, 11 * kS).none());
  EXPECT_EQ(m.state(), State::Session) << "the session goes on (its time ends it)";
}

// A sensor lost while the solve runs: the solve is cancelled (its result neither installed nor
// stored), the screen says which sensor.
TEST_F(Kiosk, ASensorLostWhileSolvingCancelsTheSolve) {
  m.onButton(press(0));
  ASSERT_EQ(m.state(), State::Calibrating);
  ASSERT_TRUE(m.onCalibrationCollected(2 * kS).has(Action::SolveCalibration));
  const Actions a = m.onSensorLost(1, 2 * kS + 1);
  EXPECT_TRUE(a.has(Action::CancelCalibration));
  EXPECT_EQ(m.calibrationStep(), CalibrationStep::Failed);
  EXPECT_EQ(m.failure(), FailureReason::SensorLost);
  m.onCalibrationSolved(true, 3 * kS);  // the late result changes nothing
  EXPECT_FALSE(m.calibrated());
}

TEST_F(Kiosk, StartWhenCalibratedGoesStraightToTheCountdown) {
  m.setCalibrated(true);
  const Actions a = m.onButton(press(kS));
  EXPECT_FALSE(a.has(Action::BeginCalibration));
  EXPECT_EQ(m.state(), State::Countdown);
}

TEST_F(Kiosk, LongPressRecalibratesAndReturnsToIdle) {
  m.setCalibrated(true);
  std::int64_t now = kS;
  EXPECT_TRUE(m.onButton(press(now, Button::Start, Press::Long)).has(Action::BeginCalibration));
  EXPECT_FALSE(m.sessionAfterCalibration());
  calibrate(now, true);
  m.tick(now + t.calibratedShowUs);
  EXPECT_EQ(m.state(), State::Idle);
}

TEST_F(Kiosk, CalibrateButtonCalibrates) {
  EXPECT_TRUE(m.onButton(press(kS, Button::Calibrate)).has(Action::BeginCalibration));
  EXPECT_EQ(m.state(), State::Calibrating);
}

TEST_F(Kiosk, RefusedCalibrationShowsTheReasonThenIdleAndKeepsThePrevious) {
  m.setCalibrated(true);
  std::int64_t now = kS;
  m.onButton(press(now, Button::Calibrate));
  calibrate(now, false);
  EXPECT_EQ(m.calibrationStep(), CalibrationStep::Failed);
  EXPECT_EQ(m.failure(), FailureReason::Refused);
  EXPECT_TRUE(m.calibrated());  // the previous calibration stays
  m.tick(now + t.failureShowUs);
  EXPECT_EQ(m.state(), State::Idle);
}

TEST_F(Kiosk, CalibrationGivesUpWhenTheUserIsNotSeen) {
  m.onButton(press(kS));
  const Actions a = m.tick(kS + t.collectTimeoutUs);
  EXPECT_TRUE(a.has(Action::CancelCalibration));
  EXPECT_EQ(m.calibrationStep(), CalibrationStep::Failed);
  EXPECT_EQ(m.failure(), FailureReason::NotSeen);
  EXPECT_FALSE(m.calibrated());
}

TEST_F(Kiosk, SensorLostWhileCollectingFailsTheCalibrationNamingIt) {
  m.onButton(press(kS));
  m.onSensorLost(1, 2 * kS);
  EXPECT_EQ(m.calibrationStep(), CalibrationStep::Failed);
  EXPECT_EQ(m.failure(), FailureReason::SensorLost);
  EXPECT_EQ(m.failedSensor(), 1u);
}

TEST_F(Kiosk, PressesCancelCalibrationAndCountdown) {
  m.onButton(press(kS));
  EXPECT_TRUE(m.onButton(press(2 * kS)).has(Action::CancelCalibration));
  EXPECT_EQ(m.state(), State::Idle);
  m.setCalibrated(true);
  m.onButton(press(3 * kS));
  EXPECT_EQ(m.state(), State::Countdown);
  m.onButton(press(4 * kS));
  EXPECT_EQ(m.state(), State::Idle);
}

TEST_F(Kiosk, StartDuringTheSessionEndsItWithAResult) {
  m.setCalibrated(true);
  m.onButton(press(kS));
  m.tick(kS + t.countdownUs);
  ASSERT_EQ(m.state(), State::Session);
  EXPECT_TRUE(m.onButton(press(5 * kS, Button::Next)).none());  // next does nothing in a session
  EXPECT_TRUE(m.onButton(press(6 * kS)).has(Action::EndSession));
  EXPECT_EQ(m.state(), State::Scoring);
  m.onSessionScored(6 * kS + 1);
  EXPECT_EQ(m.state(), State::Result);
  m.onButton(press(7 * kS));
  EXPECT_EQ(m.state(), State::Idle);
}

TEST_F(Kiosk, SessionLimitShortensTheSession) {
  m.setCalibrated(true);
  m.setSessionLimit(4 * kS);
  m.onButton(press(0));
  m.tick(t.countdownUs);
  EXPECT_TRUE(m.tick(t.countdownUs + 4 * kS).has(Action::EndSession));
}

TEST_F(Kiosk, NextSelectsTheNextRoutineAndWrapsLongPressTogglesFeedback) {
  EXPECT_TRUE(m.onButton(press(kS, Button::Next)).has(Action::NextRoutine));
  EXPECT_EQ(m.selected(), 1u);
  m.onButton(press(kS, Button::Next));
  m.onButton(press(kS, Button::Next));
  EXPECT_EQ(m.selected(), 0u);
  EXPECT_TRUE(m.feedbackNextSession());
  m.onButton(press(kS, Button::Next, Press::Long));
  EXPECT_FALSE(m.feedbackNextSession());
  m.setCalibrated(true);
  m.onButton(press(2 * kS));
  m.tick(2 * kS + t.countdownUs);
  EXPECT_FALSE(m.sessionFeedback());  // the control condition for this session
}

TEST_F(Kiosk, ASensorLostMidSessionKeepsTheSessionAndItRejoins) {
  m.setCalibrated(true);
  m.onButton(press(0));
  m.tick(t.countdownUs);
  ASSERT_EQ(m.state(), State::Session);
  m.onSensorLost(1, 5 * kS);
  EXPECT_EQ(m.state(), State::Session);
  EXPECT_EQ(m.lostDuringSession(), 2u);
  EXPECT_EQ(m.present(), 1u);
  m.onSensorBack(1, 6 * kS);
  EXPECT_EQ(m.lostDuringSession(), 0u);
  std::size_t back = 9;
  EXPECT_TRUE(m.backNotice(6 * kS + 1, back));
  EXPECT_EQ(back, 1u);
  EXPECT_FALSE(m.backNotice(6 * kS + t.noticeShowUs, back));
  EXPECT_EQ(m.state(), State::Session);
}

TEST_F(Kiosk, EverySensorLostEndsTheSession) {
  m.setCalibrated(true);
  m.onButton(press(0));
  m.tick(t.countdownUs);
  m.onSensorLost(0, 5 * kS);
  EXPECT_TRUE(m.onSensorLost(1, 5 * kS).has(Action::EndSession));
  EXPECT_EQ(m.state(), State::Scoring);
}

TEST_F(Kiosk, MessagesForSensorsMissingAndBackInIdleThenReturn) {
  m.onSensorLost(1, kS);
  EXPECT_EQ(m.state(), State::Message);
  EXPECT_EQ(m.messageTopic(), MessageTopic::SensorMissing);
  EXPECT_EQ(m.messageSensor(), 1u);
  m.tick(kS + t.messageShowUs);
  EXPECT_EQ(m.state(), State::Idle);
  // Calibration needs every sensor: start names the missing one.
  m.onButton(press(10 * kS));
  EXPECT_EQ(m.state(), State::Message);
  EXPECT_EQ(m.messageTopic(), MessageTopic::SensorMissing);
  m.onButton(press(11 * kS));  // any press dismisses
  EXPECT_EQ(m.state(), State::Idle);
  m.onSensorBack(1, 12 * kS);
  EXPECT_EQ(m.messageTopic(), MessageTopic::SensorBack);
  m.tick(12 * kS + t.messageShowUs);
  EXPECT_EQ(m.state(), State::Idle);
}

TEST_F(Kiosk, NoSensorAtAllSaysSo) {
  m.onSensorLost(0, kS);
  m.onSensorLost(1, kS);
  m.tick(kS + t.messageShowUs);
  m.onButton(press(10 * kS));
  EXPECT_EQ(m.state(), State::Message);
  EXPECT_EQ(m.messageTopic(), MessageTopic::NoSensor);
}

TEST_F(Kiosk, CalibratedWithOneSensorMissingStillRunsASession) {
  m.setCalibrated(true);
  m.onSensorLost(1, kS);
  m.tick(kS + t.messageShowUs);
  m.onButton(press(10 * kS));
  EXPECT_EQ(m.state(), State::Countdown);
  m.tick(10 * kS + t.countdownUs);
  EXPECT_EQ(m.state(), State::Session);
  EXPECT_EQ(m.lostDuringSession(), 2u);  // the screen says which sensor is missing
}

TEST_F(Kiosk, NextTimeoutIsTheNextTimedTransition) {
  EXPECT_EQ(m.nextTimeoutUs(), std::numeric_limits<std::int64_t>::max());
  m.setCalibrated(true);
  m.onButton(press(kS));
  EXPECT_EQ(m.nextTimeoutUs(), kS + t.countdownUs);
}

}  // namespace
}  // namespace tandem::kiosk
