#include "kiosk/kiosk_machine.hpp"

#include <algorithm>
#include <limits>

namespace tandem::kiosk {

const char* stateName(State s) noexcept {
  switch (s) {
    case State::Idle:
      return "idle";
    case State::Calibrating:
      return "calibrating";
    case State::Countdown:
      return "countdown";
    case State::Session:
      return "session";
    case State::Scoring:
      return "scoring";
    case State::Result:
      return "result";
    case State::Message:
      return "message";
    case State::Technician:
      return "technician";
  }
  return "?";
}

void KioskMachine::configure(const Timings& timings, std::size_t sensors, std::size_t routines,
                             bool feedback) noexcept {
  t_ = timings;
  sensors_ = std::clamp<std::size_t>(sensors, 1, 32);
  routines_ = std::max<std::size_t>(routines, 1);
  feedback_ = feedback;
  sessionFeedback_ = feedback;
  present_ = allMask();
  state_ = State::Idle;
  selected_ = 0;
  lostInSession_ = 0;
  idleStep_ = firstIdleStep();
  pressedInIdle_ = false;
}

void KioskMachine::setProfiles(std::size_t count, std::size_t current) noexcept {
  profiles_ = std::max<std::size_t>(count, 1);
  profile_ = std::min(current, profiles_ - 1);
  // Before anyone pressed anything the idle screen opens on its first step; a roster arriving
  // (or changing) then may add or remove the "who are you?" step.
  if (state_ == State::Idle && (!pressedInIdle_ || !profileStepOffered()))
    idleStep_ = firstIdleStep();
}

void KioskMachine::setNextButton(bool present) noexcept {
  hasNext_ = present;
  if (state_ == State::Idle && (!pressedInIdle_ || !profileStepOffered()))
    idleStep_ = firstIdleStep();
}

Actions KioskMachine::enter(State s, std::int64_t nowUs) noexcept {
  Actions a;
  // Idle opens on its first step, except when coming back from a message over it.
  if (s == State::Idle && state_ != State::Message) {
    idleStep_ = firstIdleStep();
    pressedInIdle_ = false;
    lastPressUs_ = nowUs;
  }
  if (s == State::Countdown) speechMuted_ = false;  // each session speaks until muted
  state_ = s;
  enteredUs_ = nowUs;
  if (s == State::Session) {
    sessionFeedback_ = feedback_;
    lostInSession_ = allMask() & ~present_;
    backUntilUs_ = 0;
    a.add(Action::BeginSession);
  }
  return a;
}

Actions KioskMachine::beginCalibration(bool thenSession, std::int64_t nowUs) noexcept {
  if (present_ == 0) return showMessage(MessageTopic::NoSensor, 0, nowUs);
  if (!allPresent()) {
    // Every sensor must see the user to be placed (SPEC §5): name the first missing one.
    std::size_t missing = 0;
    while (missing < sensors_ && (present_ & (1u << missing))) ++missing;
    return showMessage(MessageTopic::SensorMissing, missing, nowUs);
  }
  Actions a = enter(State::Calibrating, nowUs);
  calStep_ = CalibrationStep::Collecting;
  stepUs_ = nowUs;
  failure_ = FailureReason::None;
  thenSession_ = thenSession;
  thenRecord_ = false;
  a.add(Action::BeginCalibration);
  return a;
}

Actions KioskMachine::failCalibration(FailureReason why, std::size_t sensor,
                                      std::int64_t nowUs) noexcept {
  Actions a;
  // Collecting stops; a solve in flight is dropped (neither installed nor stored).
  if (calStep_ == CalibrationStep::Collecting || calStep_ == CalibrationStep::Solving)
    a.add(Action::CancelCalibration);
  calStep_ = CalibrationStep::Failed;
  stepUs_ = nowUs;
  failure_ = why;
  failedSensor_ = sensor;
  return a;
}

Actions KioskMachine::showMessage(MessageTopic topic, std::size_t sensor,
                                  std::int64_t nowUs) noexcept {
  if (state_ != State::Message) messageReturn_ = state_;
  topic_ = topic;
  topicSensor_ = sensor;
  state_ = State::Message;
  enteredUs_ = nowUs;
  return {};
}

Actions KioskMachine::startPressed(std::int64_t nowUs) noexcept {
  if (present_ == 0) return showMessage(MessageTopic::NoSensor, 0, nowUs);
  if (!calibrated_) return beginCalibration(true, nowUs);
  return enter(State::Countdown, nowUs);
}

Actions KioskMachine::onButton(const ButtonEvent& e) noexcept {
  const std::int64_t now = e.timeUs;
  const bool isShort = e.kind == Press::Short;
  switch (state_) {
    case State::Idle:
      return idlePressed(e);
    case State::Calibrating: {
      // A long start press (or calibrate) while a result is shown starts over; anything else
      // cancels.
      if (!isShort && e.button == Button::Start) return beginCalibration(thenSession_, now);
      Actions a;
      if (calStep_ == CalibrationStep::Collecting) a.add(Action::CancelCalibration);
      if (calStep_ == CalibrationStep::Solving) a.add(Action::CancelCalibration);
      Actions b = enter(State::Idle, now);
      a.bits |= b.bits;
      return a;
    }
    case State::Countdown:
    case State::Session:
      if (e.button == Button::Start && !isShort) {
        speechMuted_ = true;
        mutedUs_ = now;
        return {};
      }
      if (state_ == State::Countdown) return enter(State::Idle, now);
      if (e.button == Button::Start) return endSession(now);
      return {};
    case State::Scoring:
      return {};  // the result comes in a moment
    case State::Result:
      if (e.button == Button::Start && !isShort) return beginCalibration(false, now);
      return enter(State::Idle, now);
    case State::Message:
      return enter(messageReturn_ == State::Message ? State::Idle : messageReturn_, now);
    case State::Technician:
      return technicianPressed(e);
  }
  return {};
}

Actions KioskMachine::idlePressed(const ButtonEvent& e) noexcept {
  const std::int64_t now = e.timeUs;
  const bool isShort = e.kind == Press::Short;
  pressedInIdle_ = true;
  lastPressUs_ = now;
  if (e.button == Button::Start) {
    if (!isShort) return beginCalibration(false, now);
    // "That's me": on to the routine, or straight on when there is only one routine to take.
    if (idleStep_ == IdleStep::Profile && routines_ > 1) {
      idleStep_ = IdleStep::Routine;
      return {};
    }
    return startPressed(now);
  }
  if (e.button == Button::Calibrate) {
    if (!isShort && recordingAvailable_) return enterTechnician(RecordStep::Ready, now);
    return beginCalibration(false, now);
  }
  if (e.button == Button::Next) {
    if (!isShort) {
      feedback_ = !feedback_;
      return {};
    }
    Actions a;
    if (idleStep_ == IdleStep::Profile) {
      profile_ = (profile_ + 1) % profiles_;
      a.add(Action::NextProfile);
    } else {
      selected_ = (selected_ + 1) % routines_;
      a.add(Action::NextRoutine);
    }
    return a;
  }
  return {};
}

Actions KioskMachine::enterTechnician(RecordStep step, std::int64_t nowUs) noexcept {
  Actions a = enter(State::Technician, nowUs);
  recStep_ = step;
  recStepUs_ = nowUs;
  if (step == RecordStep::Recording) {
    marks_ = 0;
    a.add(Action::BeginRecording);
  }
  return a;
}

Actions KioskMachine::technicianPressed(const ButtonEvent& e) noexcept {
  const std::int64_t now = e.timeUs;
  const bool isShort = e.kind == Press::Short;
  switch (recStep_) {
    case RecordStep::Ready:
      if (e.button == Button::Start && isShort) {
        if (present_ == 0) return showMessage(MessageTopic::NoSensor, 0, now);
        if (!calibrated_) {
          Actions a = beginCalibration(false, now);
          thenRecord_ = state_ == State::Calibrating;
          return a;
        }
        return enterTechnician(RecordStep::Countdown, now);
      }
      if (e.button == Button::Start) return {};  // a long start here means nothing
      return enter(State::Idle, now);            // next or calibrate: leave
    case RecordStep::Countdown:
      return enterTechnician(RecordStep::Ready, now);  // any press cancels the countdown
    case RecordStep::Recording: {
      Actions a;
      if (e.button == Button::Next && isShort) {
        ++marks_;
        a.add(Action::MarkStep);
        return a;
      }
      if (e.button != Button::Start) return {};
      if (!isShort) {  // discard the take
        a = enterTechnician(RecordStep::Ready, now);
        a.add(Action::CancelRecording);
        return a;
      }
      a = enterTechnician(RecordStep::Saving, now);
      a.add(Action::EndRecording);
      return a;
    }
    case RecordStep::Saving:
      return {};  // the file is being written: nothing to cancel
    case RecordStep::Saved:
    case RecordStep::Failed:
      return enter(State::Idle, now);
  }
  return {};
}

Actions KioskMachine::onRecordingFull(std::int64_t nowUs) noexcept {
  if (state_ != State::Technician || recStep_ != RecordStep::Recording) return {};
  Actions a = enterTechnician(RecordStep::Saving, nowUs);
  a.add(Action::EndRecording);
  return a;
}

Actions KioskMachine::onRecordingSaved(bool ok, std::int64_t nowUs) noexcept {
  if (state_ != State::Technician || recStep_ != RecordStep::Saving) return {};
  return enterTechnician(ok ? RecordStep::Saved : RecordStep::Failed, nowUs);
}

std::int64_t KioskMachine::recordingElapsedUs(std::int64_t nowUs) const noexcept {
  return state_ == State::Technician && recStep_ == RecordStep::Recording ? nowUs - recStepUs_ : 0;
}

Actions KioskMachine::endSession(std::int64_t nowUs) noexcept {
  Actions a = enter(State::Scoring, nowUs);
  a.add(Action::EndSession);
  ++sessions_;
  return a;
}

Actions KioskMachine::onSessionScored(std::int64_t nowUs) noexcept {
  if (state_ != State::Scoring) return {};
  return enter(State::Result, nowUs);
}

Actions KioskMachine::onCalibrationCollected(std::int64_t nowUs) noexcept {
  if (state_ != State::Calibrating || calStep_ != CalibrationStep::Collecting) return {};
  calStep_ = CalibrationStep::Solving;
  stepUs_ = nowUs;
  Actions a;
  a.add(Action::SolveCalibration);
  return a;
}

Actions KioskMachine::onCalibrationSolved(bool ok, std::int64_t nowUs) noexcept {
  if (state_ != State::Calibrating || calStep_ != CalibrationStep::Solving) return {};
  if (!ok) return failCalibration(FailureReason::Refused, 0, nowUs);
  calibrated_ = true;
  calStep_ = CalibrationStep::Succeeded;
  stepUs_ = nowUs;
  return {};
}

Actions KioskMachine::onSensorLost(std::size_t sensor, std::int64_t nowUs) noexcept {
  if (sensor >= sensors_) return {};
  const std::uint32_t bit = 1u << sensor;
  if (!(present_ & bit)) return {};
  present_ &= ~bit;
  switch (state_) {
    case State::Session:
      lostInSession_ |= bit;
      if (present_ == 0) return endSession(nowUs);  // nobody watches: close with what it has
      return {};
    case State::Scoring:
      return {};
    case State::Calibrating:
      if (calStep_ == CalibrationStep::Collecting || calStep_ == CalibrationStep::Solving)
        return failCalibration(FailureReason::SensorLost, sensor, nowUs);
      return {};
    case State::Idle:
    case State::Result:
    case State::Message:
      return showMessage(MessageTopic::SensorMissing, sensor, nowUs);
    case State::Countdown:
      return showMessage(MessageTopic::SensorMissing, sensor, nowUs);
    case State::Technician:
      if (recStep_ == RecordStep::Recording) {  // the others go on; nobody left: keep the take
        if (present_ != 0) return {};
        Actions a = enterTechnician(RecordStep::Saving, nowUs);
        a.add(Action::EndRecording);
        return a;
      }
      if (recStep_ == RecordStep::Saving) return {};
      if (recStep_ == RecordStep::Countdown) recStep_ = RecordStep::Ready;
      return showMessage(MessageTopic::SensorMissing, sensor, nowUs);
  }
  return {};
}

Actions KioskMachine::onSensorBack(std::size_t sensor, std::int64_t nowUs) noexcept {
  if (sensor >= sensors_) return {};
  const std::uint32_t bit = 1u << sensor;
  if (present_ & bit) return {};
  present_ |= bit;
  if (state_ == State::Session) {
    lostInSession_ &= ~bit;
    backSensor_ = sensor;
    backUntilUs_ = nowUs + t_.noticeShowUs;
    return {};
  }
  if (state_ == State::Calibrating || state_ == State::Scoring) return {};
  if (state_ == State::Technician &&
      (recStep_ == RecordStep::Recording || recStep_ == RecordStep::Saving))
    return {};
  return showMessage(MessageTopic::SensorBack, sensor, nowUs);
}

Actions KioskMachine::onCalibrationVoid(std::size_t sensor, std::int64_t nowUs) noexcept {
  calibrated_ = false;
  if (state_ != State::Idle && state_ != State::Result && state_ != State::Message) return {};
  return showMessage(MessageTopic::Recalibrate, sensor, nowUs);
}

Actions KioskMachine::onNobodyInView(std::int64_t nowUs) noexcept {
  if (state_ != State::Session) return {};
  Actions a = enter(State::Idle, nowUs);
  a.bits |= showMessage(MessageTopic::NobodyInView, 0, nowUs).bits;
  a.add(Action::AbandonSession);
  return a;
}

Actions KioskMachine::onInputLost(std::size_t input, std::int64_t nowUs) noexcept {
  if (state_ != State::Idle && state_ != State::Result && state_ != State::Message) return {};
  return showMessage(MessageTopic::ButtonsLost, input, nowUs);
}

Actions KioskMachine::onInputBack(std::size_t input, std::int64_t nowUs) noexcept {
  if (state_ != State::Idle && state_ != State::Result && state_ != State::Message) return {};
  return showMessage(MessageTopic::ButtonsBack, input, nowUs);
}

Actions KioskMachine::onStickExport(std::int64_t nowUs) noexcept {
  if (state_ != State::Idle && state_ != State::Result && state_ != State::Message) return {};
  return showMessage(MessageTopic::StickExport, 0, nowUs);
}

bool KioskMachine::backNotice(std::int64_t nowUs, std::size_t& sensor) const noexcept {
  if (state_ != State::Session || nowUs >= backUntilUs_) return false;
  sensor = backSensor_;
  return true;
}

int KioskMachine::countdownSecondsLeft(std::int64_t nowUs) const noexcept {
  const std::int64_t left = t_.countdownUs - (nowUs - enteredUs_);
  return static_cast<int>(std::max<std::int64_t>(0, (left + 999'999) / 1'000'000));
}

std::int64_t KioskMachine::sessionElapsedUs(std::int64_t nowUs) const noexcept {
  return state_ == State::Session ? nowUs - enteredUs_ : 0;
}

std::int64_t KioskMachine::sessionLengthUs() const noexcept {
  const std::int64_t natural = routineUs_ + t_.graceUs;
  return sessionLimitUs_ > 0 ? std::min(natural, sessionLimitUs_) : natural;
}

std::int64_t KioskMachine::nextTimeoutUs() const noexcept {
  switch (state_) {
    case State::Idle:
      return idleStep_ == IdleStep::Routine && profileStepOffered()
                 ? lastPressUs_ + t_.pickTimeoutUs
                 : std::numeric_limits<std::int64_t>::max();
    case State::Calibrating:
      switch (calStep_) {
        case CalibrationStep::Collecting:
          return stepUs_ + t_.collectTimeoutUs;
        case CalibrationStep::Solving:
          return std::numeric_limits<std::int64_t>::max();
        case CalibrationStep::Succeeded:
          return stepUs_ + t_.calibratedShowUs;
        case CalibrationStep::Failed:
          return stepUs_ + t_.failureShowUs;
      }
      break;
    case State::Countdown:
      return graderReady_ ? enteredUs_ + t_.countdownUs : std::numeric_limits<std::int64_t>::max();
    case State::Session:
      return enteredUs_ + sessionLengthUs();
    case State::Scoring:
      return std::numeric_limits<std::int64_t>::max();
    case State::Result:
      return enteredUs_ + t_.resultShowUs;
    case State::Message:
      return enteredUs_ + t_.messageShowUs;
    case State::Technician:
      switch (recStep_) {
        case RecordStep::Ready:
          return recStepUs_ + t_.technicianIdleUs;
        case RecordStep::Countdown:
          return recStepUs_ + t_.countdownUs;
        case RecordStep::Recording:
          return std::numeric_limits<std::int64_t>::max();
        case RecordStep::Saving:
          return recStepUs_ + t_.savingTimeoutUs;
        case RecordStep::Saved:
          return recStepUs_ + t_.resultShowUs;
        case RecordStep::Failed:
          return recStepUs_ + t_.failureShowUs;
      }
      break;
  }
  return std::numeric_limits<std::int64_t>::max();
}

Actions KioskMachine::tick(std::int64_t nowUs) noexcept {
  if (nowUs < nextTimeoutUs()) return {};
  switch (state_) {
    case State::Idle:
      // Nobody chose an exercise for a while: ask who is there again (the pick stays).
      idleStep_ = IdleStep::Profile;
      pressedInIdle_ = false;
      return {};
    case State::Calibrating:
      switch (calStep_) {
        case CalibrationStep::Collecting:
          return failCalibration(FailureReason::NotSeen, 0, nowUs);
        case CalibrationStep::Solving:
          return {};
        case CalibrationStep::Succeeded:
          if (thenRecord_) return enterTechnician(RecordStep::Countdown, nowUs);
          return enter(thenSession_ ? State::Countdown : State::Idle, nowUs);
        case CalibrationStep::Failed:
          return enter(State::Idle, nowUs);
      }
      return {};
    case State::Countdown:
      if (!graderReady_) return {};  // the loop tells when it is (setGraderReady)
      return enter(State::Session, nowUs);
    case State::Session:
      return endSession(nowUs);
    case State::Scoring:
      return {};
    case State::Result:
      return enter(State::Idle, nowUs);
    case State::Technician:
      if (recStep_ == RecordStep::Countdown) return enterTechnician(RecordStep::Recording, nowUs);
      if (recStep_ == RecordStep::Saving) {
        Actions a = enterTechnician(RecordStep::Failed, nowUs);
        a.add(Action::GiveUpSaving);
        return a;
      }
      return enter(State::Idle, nowUs);  // left alone, saved or failed: back to the users
    case State::Message: {
      const State back = messageReturn_;
      // Back to where it came from, unless that was a timed screen whose moment has passed.
      return enter(back == State::Idle || back == State::Result ? back : State::Idle, nowUs);
    }
  }
  return {};
}

}  // namespace tandem::kiosk
