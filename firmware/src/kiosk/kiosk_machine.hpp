#pragma once
// The kiosk's states (SPEC §10) as a pure state machine: button events, facts from the frame
// loop (a sensor lost or back, calibration collected or solved) and the time go in; the state
// and the actions for the loop come out. No I/O, no clock of its own (tests drive it with
// synthetic time), no allocation.
//
//   Idle --start--> Countdown (calibrated) or Calibrating (not yet; then Countdown)
//   Idle --long start / calibrate--> Calibrating (then back to Idle)
//   Idle --next--> Idle with the next routine; --long next--> feedback on/off for the next session
//   Idle has two steps when there are named profiles and a next button (SPEC §0, §10): "who are
//   you?" (next: the following profile, start: that's me) then the routine (next: the following
//   routine, start: go). A step that offers no choice is skipped: with only a start button, or
//   only the guest, or one routine, start goes at once, as the guest or the profile last picked.
//   The routine step returns to "who are you?" after pickTimeoutUs without a press.
//   Calibrating: Collecting --window full--> Solving --ok--> Succeeded (shown) --> Countdown/Idle
//                                                    --refused--> Failed (reason shown) --> Idle
//                Collecting too long (a sensor does not see the user) or a sensor lost: Failed
//   Countdown --time (and the grader ready)--> Session; Session --routine end + grace, or
//   start--> Scoring (the session is closed off the loop) --scored--> Result --> Idle
//   Countdown, Session --long start--> the same, the spoken cues muted until the session's end
//   Message (sensor missing, sensor back, no sensor, error) --time or any press--> where it came
//   from
//   Idle --long calibrate--> Technician (SPEC §9, when the box keeps recordings): Ready --start-->
//   (Calibrating, when not calibrated) --> Countdown --time--> Recording (next: a step begins,
//   start: stop, long start: discard) --> Saving --saved or refused--> Saved / Failed (where it
//   went, or why not; Failed also when the save does not answer in savingTimeoutUs) --time or a
//   press--> Idle. Ready --next, calibrate or time--> Idle.
//   Long calibrate, because the calibrate button is the technician's one: the optional third
//   button or a key of the keyboard a technician plugs in; a box's users have start (and next),
//   whose long presses already mean recalibrate and feedback off.
// A sensor lost during a session does not stop it: the loop votes with the others and the
// machine keeps a notice for the screen; the sensor rejoins when it is back. Every press
// cancels what is under way outside a session (start in calibration or countdown goes to Idle).

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/buttons.hpp"

namespace tandem::kiosk {

// The buttons and their presses as core's ButtonLogic classifies them (core/buttons.hpp).
using Button = ::tandem::Button;
using Press = ::tandem::PressKind;
using ButtonEvent = ::tandem::ButtonEvent;

enum class State : std::uint8_t {
  Idle,
  Calibrating,
  Countdown,
  Session,
  Scoring,
  Result,
  Message,
  Technician
};
enum class RecordStep : std::uint8_t { Ready, Countdown, Recording, Saving, Saved, Failed };
enum class CalibrationStep : std::uint8_t { Collecting, Solving, Succeeded, Failed };
enum class MessageTopic : std::uint8_t {
  SensorMissing,
  SensorBack,
  NoSensor,
  Error,
  ButtonsLost,
  ButtonsBack,
  NobodyInView,
  Recalibrate,
  StickExport
};
enum class FailureReason : std::uint8_t { None, Refused, NotSeen, SensorLost, SensorMissing };

const char* stateName(State s) noexcept;

// What the loop must do now (several at once are possible).
enum class Action : std::uint16_t {
  BeginCalibration = 1,    // reset the calibrator and collect
  SolveCalibration = 2,    // the window is full: solve (off the loop)
  CancelCalibration = 4,   // stop collecting, keep the previous calibration
  BeginSession = 8,        // reset grading, start the routine
  EndSession = 16,         // close the session cost, fill the result
  NextRoutine = 32,        // select the next routine (selected() tells which)
  NextProfile = 64,        // who trains changed (profile() tells which)
  BeginRecording = 128,    // technician: the take starts (the recorder's start)
  MarkStep = 256,          // technician: a step of the routine begins now
  EndRecording = 512,      // technician: the take ends; trim, name and save it (off the loop)
  CancelRecording = 1024,  // technician: the take is discarded
  AbandonSession = 2048,   // nobody in view: the session ends unscored and is not stored
  GiveUpSaving = 4096,     // technician: the take's save did not answer in time
};
enum class IdleStep : std::uint8_t { Profile, Routine };
struct Actions {
  std::uint16_t bits = 0;
  bool has(Action a) const noexcept { return (bits & static_cast<std::uint16_t>(a)) != 0; }
  void add(Action a) noexcept { bits |= static_cast<std::uint16_t>(a); }
  bool none() const noexcept { return bits == 0; }
};

// How long each screen stays; chosen for a person reading from 3 m (SPEC §10), not measured.
struct Timings {
  std::int64_t countdownUs = 3'000'000;
  std::int64_t graceUs = 2'000'000;            // after the routine's end
  std::int64_t collectTimeoutUs = 12'000'000;  // calibration gives up: the user is not seen
  std::int64_t calibratedShowUs = 2'000'000;   // "calibrated" before going on
  std::int64_t failureShowUs = 6'000'000;      // the reason, long enough to read
  std::int64_t resultShowUs = 30'000'000;
  std::int64_t messageShowUs = 4'000'000;
  std::int64_t noticeShowUs = 4'000'000;  // "sensor back" during a session
  // The routine step goes back to "who are you?": long enough to read a list of exercises and
  // press next through it, short enough that the next member is not shown the last one's name.
  std::int64_t pickTimeoutUs = 60'000'000;
  std::int64_t technicianIdleUs = 120'000'000;  // technician mode left alone goes back to idle
  // A take's save (a 10-minute take is a few MB on the card) not answered by then: the screen
  // says so and the kiosk goes on; a slow or failing card must not freeze it.
  std::int64_t savingTimeoutUs = 30'000'000;
};

class KioskMachine {
 public:
  void configure(const Timings& timings, std::size_t sensors, std::size_t routines,
                 bool feedback) noexcept;

  Actions onButton(const ButtonEvent& e) noexcept;
  Actions onCalibrationCollected(std::int64_t nowUs) noexcept;
  Actions onCalibrationSolved(bool ok, std::int64_t nowUs) noexcept;
  Actions onSensorLost(std::size_t sensor, std::int64_t nowUs) noexcept;
  Actions onSensorBack(std::size_t sensor, std::int64_t nowUs) noexcept;
  // A button input unplugged or back (input: its index): said on the screen outside a session
  // and a take (during those the buttons only end them, and the time ends them too).
  Actions onInputLost(std::size_t input, std::int64_t nowUs) noexcept;
  // A sensor was moved or replaced: the calibration is void (the next start calibrates first);
  // said at once outside a session, after it otherwise (the session goes on with the others).
  Actions onCalibrationVoid(std::size_t sensor, std::int64_t nowUs) noexcept;
  // Nobody was in view for the loop's timeout during a session: it ends unstored, and the screen
  // says why before the idle screen.
  Actions onNobodyInView(std::int64_t nowUs) noexcept;
  Actions onInputBack(std::size_t input, std::int64_t nowUs) noexcept;
  // A stick's export ended (done, refused or failed): said on the screen outside a session, a
  // calibration and a take; nothing happens elsewhere (the loop asks again later).
  Actions onStickExport(std::int64_t nowUs) noexcept;
  Actions tick(std::int64_t nowUs) noexcept;
  // Technician mode: the recorder's storage is full (the take stops), the take saved or refused.
  Actions onRecordingFull(std::int64_t nowUs) noexcept;
  Actions onRecordingSaved(bool ok, std::int64_t nowUs) noexcept;
  // The session's end was closed (off the loop): the result is there.
  Actions onSessionScored(std::int64_t nowUs) noexcept;
  // Whether the grader is the loop's (not busy off the loop selecting a routine or closing a
  // session): a countdown does not begin the session before.
  void setGraderReady(bool ready) noexcept { graderReady_ = ready; }
  bool graderReady() const noexcept { return graderReady_; }

  // The routine of the coming session (its length) and an optional cap on the session (0: none).
  void setRoutineLength(std::int64_t us) noexcept { routineUs_ = us; }
  void setSessionLimit(std::int64_t us) noexcept { sessionLimitUs_ = us; }
  // A calibration restored from the store, or invalidated (a sensor moved or replaced).
  void setCalibrated(bool calibrated) noexcept { calibrated_ = calibrated; }
  // The profiles on offer (the guest first, so at least 1) and the one picked now (an index).
  // Called at start and whenever the roster changes; the pick is kept by the caller's id.
  void setProfiles(std::size_t count, std::size_t current) noexcept;
  // Whether a next button exists (with only start, the idle screen asks nothing).
  void setNextButton(bool present) noexcept;
  // Whether recordings can be kept (a routine folder of the box's own); false: no technician mode.
  void setRecordingAvailable(bool available) noexcept { recordingAvailable_ = available; }

  State state() const noexcept { return state_; }
  CalibrationStep calibrationStep() const noexcept { return calStep_; }
  FailureReason failure() const noexcept { return failure_; }
  std::size_t failedSensor() const noexcept { return failedSensor_; }
  MessageTopic messageTopic() const noexcept { return topic_; }
  std::size_t messageSensor() const noexcept { return topicSensor_; }
  std::int64_t enteredUs() const noexcept { return enteredUs_; }
  bool calibrated() const noexcept { return calibrated_; }
  bool sessionAfterCalibration() const noexcept { return thenSession_; }
  std::size_t selected() const noexcept { return selected_; }
  std::size_t profile() const noexcept { return profile_; }
  std::size_t profileCount() const noexcept { return profiles_; }
  IdleStep idleStep() const noexcept { return idleStep_; }
  bool profileStepOffered() const noexcept { return hasNext_ && profiles_ > 1; }
  RecordStep recordStep() const noexcept { return recStep_; }
  std::size_t stepsMarked() const noexcept { return marks_; }
  bool recordAfterCalibration() const noexcept { return thenRecord_; }
  std::int64_t recordingElapsedUs(std::int64_t nowUs) const noexcept;
  bool feedbackNextSession() const noexcept { return feedback_; }
  bool sessionFeedback() const noexcept { return sessionFeedback_; }
  // A long start press in the countdown or the session mutes the spoken cues until the session's
  // end (a short press still ends the session).
  bool speechMuted() const noexcept { return speechMuted_; }
  bool speechMutedRecently(std::int64_t nowUs) const noexcept {
    return speechMuted_ && nowUs - mutedUs_ < t_.noticeShowUs;
  }
  std::uint32_t present() const noexcept { return present_; }
  // During a session: sensors lost now, and the one back recently (for a notice).
  std::uint32_t lostDuringSession() const noexcept { return lostInSession_; }
  bool backNotice(std::int64_t nowUs, std::size_t& sensor) const noexcept;
  int countdownSecondsLeft(std::int64_t nowUs) const noexcept;
  std::int64_t sessionElapsedUs(std::int64_t nowUs) const noexcept;
  std::int64_t sessionLengthUs() const noexcept;
  std::uint64_t sessionsCompleted() const noexcept { return sessions_; }
  // The next time tick() may change something (for the loop's deadline).
  std::int64_t nextTimeoutUs() const noexcept;

 private:
  Actions enter(State s, std::int64_t nowUs) noexcept;
  Actions startPressed(std::int64_t nowUs) noexcept;
  Actions beginCalibration(bool thenSession, std::int64_t nowUs) noexcept;
  Actions failCalibration(FailureReason why, std::size_t sensor, std::int64_t nowUs) noexcept;
  Actions showMessage(MessageTopic topic, std::size_t sensor, std::int64_t nowUs) noexcept;
  Actions idlePressed(const ButtonEvent& e) noexcept;
  Actions technicianPressed(const ButtonEvent& e) noexcept;
  Actions enterTechnician(RecordStep step, std::int64_t nowUs) noexcept;
  Actions endSession(std::int64_t nowUs) noexcept;
  IdleStep firstIdleStep() const noexcept {
    return profileStepOffered() ? IdleStep::Profile : IdleStep::Routine;
  }
  bool allPresent() const noexcept { return present_ == allMask(); }
  std::uint32_t allMask() const noexcept { return sensors_ >= 32 ? ~0u : (1u << sensors_) - 1u; }

  Timings t_;
  std::size_t sensors_ = 2;
  std::size_t routines_ = 1;
  State state_ = State::Idle;
  State messageReturn_ = State::Idle;
  CalibrationStep calStep_ = CalibrationStep::Collecting;
  FailureReason failure_ = FailureReason::None;
  std::size_t failedSensor_ = 0;
  MessageTopic topic_ = MessageTopic::SensorMissing;
  std::size_t topicSensor_ = 0;
  std::int64_t enteredUs_ = 0;
  std::int64_t stepUs_ = 0;  // when the calibration step began
  std::int64_t routineUs_ = 0;
  std::int64_t sessionLimitUs_ = 0;
  bool calibrated_ = false;
  bool graderReady_ = true;
  bool thenSession_ = false;
  bool feedback_ = true;
  bool sessionFeedback_ = true;
  bool speechMuted_ = false;
  std::int64_t mutedUs_ = 0;
  std::size_t selected_ = 0;
  std::size_t profiles_ = 1;
  std::size_t profile_ = 0;
  bool hasNext_ = true;
  IdleStep idleStep_ = IdleStep::Routine;
  bool pressedInIdle_ = false;    // since idle was entered
  std::int64_t lastPressUs_ = 0;  // in idle
  bool recordingAvailable_ = false;
  bool thenRecord_ = false;  // the calibration was asked for by technician mode
  RecordStep recStep_ = RecordStep::Ready;
  std::int64_t recStepUs_ = 0;
  std::size_t marks_ = 0;
  std::uint32_t present_ = 0;
  std::uint32_t lostInSession_ = 0;
  std::size_t backSensor_ = 0;
  std::int64_t backUntilUs_ = 0;
  std::uint64_t sessions_ = 0;
};

}  // namespace tandem::kiosk
