#pragma once
// The frame loop (SPEC §1, DESIGN.md "Data flow" and "Threads"): one thread, one poll() over the
// sensors' frame-ready descriptors, the screen's completion, the inputs, the stages' workers and
// the clock's timer. A step polls, takes the sensors' frames (tracking, pairing), runs each fused
// frame through the pipeline of stages (calibration collection -> voting -> recording ->
// grading), takes what the workers finished, ticks the kiosk state machine, draws the kiosk's
// screen without waiting for the flip, and feeds the watchdog while frames reach the screen.
// A new stage is its own file (the shape of stage.hpp) and one line of pipeline_.
//
// Memory: everything is sized in create() from the sources, the routines (the longest) and the
// settings; step() allocates nothing and never blocks on anything but the poll (sources render
// on their own threads, the calibration solve and its store, a session's close and the takes'
// writing run on workers). Errors on the frame path are counted, never thrown.
//
// Budget (SPEC §11): well under one frame period (33 ms) per frame, most of it the renderer on
// llvmpipe; latency from a sensor frame's completion to its flip under one period.
// \context create(), start(), stop() from the control thread; step() and run() from the loop
// thread; the accessors from the loop thread or after it stopped.

#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <span>

#include "kiosk/kiosk_machine.hpp"
#include "loop/calibration_stage.hpp"
#include "loop/cue_stage.hpp"
#include "loop/export_notice_stage.hpp"
#include "loop/kiosk_screens.hpp"
#include "loop/loop_settings.hpp"
#include "loop/pairing.hpp"
#include "loop/recording_stage.hpp"
#include "loop/repetition_stage.hpp"
#include "loop/sensor_intake.hpp"
#include "loop/session_grading_stage.hpp"
#include "loop/session_keeper.hpp"
#include "loop/speech_stage.hpp"
#include "loop/stage.hpp"
#include "loop/step_meter.hpp"
#include "loop/voting_stage.hpp"

namespace tandem::loop {

class FrameLoop final : private KioskEvents {
 public:
  static Result<std::unique_ptr<FrameLoop>> create(Clock& clock, LoopPorts ports,
                                                   std::span<const Routine> routines,
                                                   const LoopSettings& settings);
  ~FrameLoop();
  FrameLoop(const FrameLoop&) = delete;
  FrameLoop& operator=(const FrameLoop&) = delete;

  Result<void> start();
  void stop() noexcept;
  void step() noexcept;
  void run(const std::atomic<bool>& quit) noexcept;

  // A calibration restored from the store, with the gravity each sensor read then (for the
  // moved-sensor check; nullopt where unknown).
  void restoreCalibration(const Calibration& c,
                          std::span<const std::optional<Vec3>> gravityThen) noexcept;

  const kiosk::KioskMachine& kiosk() const noexcept { return kiosk_; }
  const LoopTimings& timings() const noexcept { return timings_; }
  const LoopCounters& counters() const noexcept { return counters_; }
  const std::optional<Calibration>& calibration() const noexcept {
    return context_.calibrated.calibration;
  }
  const SessionOutcome& lastSession() const noexcept { return context_.session.outcome; }
  // The last take of the technician mode, once saved or refused (ok, where, or why not).
  const SavedTake& lastTake() const noexcept { return recording_.lastTake(); }
  const GradingStage& grading() const noexcept { return grading_.grader(); }
  const CueStage& cues() const noexcept { return cues_; }
  const RepetitionStage& repetitions() const noexcept { return repetitions_; }
  const SpeechStage& speech() const noexcept { return speech_; }
  const TrackingStage& tracking(std::size_t sensor) const noexcept {
    return sensors_.tracking(sensor);
  }
  const display::Screen& currentScreen() const noexcept { return screens_.current(); }
  std::uint32_t presentMask() const noexcept { return kiosk_.present(); }
  const Skeleton& userInBodyFrame() const noexcept { return voting_.userInBodyFrame(); }
  // During a session: nobody has been in view for absentPauseUs (grading waits).
  bool pausedForAbsence(std::int64_t nowUs) const noexcept {
    return context_.pausedForAbsence(nowUs);
  }
  std::int64_t profileId() const noexcept { return context_.session.profileId; }  // who trains

 private:
  FrameLoop(Clock& clock, LoopPorts ports, std::span<const Routine> routines,
            const LoopSettings& s);
  Result<void> configure();

  void apply(kiosk::Actions a, std::int64_t nowUs) noexcept override;
  std::size_t buildPollSet(std::int64_t nowUs, std::int64_t& deadlineUs) noexcept;
  void takeButtons(std::int64_t nowUs) noexcept;
  void checkInputs(std::int64_t nowUs) noexcept;
  void runPipeline(std::int64_t nowUs) noexcept;
  std::int64_t redrawDueUs() const noexcept;
  void draw(std::int64_t nowUs) noexcept;
  void frameShown(std::int64_t nowUs) noexcept;
  void feedWatchdog(std::int64_t nowUs) noexcept;
  // The step's cost in the counters: the longest step, the costliest in processor time.
  void noteStep(const StepCost& cost, std::int64_t drawNs) noexcept;

  Clock& clock_;
  LoopPorts ports_;
  LoopSettings settings_;
  kiosk::KioskMachine kiosk_;
  LoopTimings timings_;
  LoopCounters counters_;
  LoopContext context_;

  SensorIntake sensors_;
  FramePairing pairing_;
  SessionKeeper sessions_;
  CalibrationStage calibration_;
  VotingStage voting_;
  RecordingStage recording_;
  RepetitionStage repetitions_;  // counts the graded frames' repetitions (closed with the grader)
  SessionGradingStage grading_{sessions_, repetitions_};
  // The fused frame's stages, in order: each sees the frame, the kiosk's actions, its worker.
  CueStage cues_{grading_};  // coaching in words, after grading
  SpeechStage speech_;  // says the session screen's cue (drawn in draw())
  ExportNoticeStage exports_;
  std::array<PipelineStage*, 8> pipeline_{&calibration_, &voting_, &recording_, &grading_,
                                          &cues_,        &repetitions_, &speech_, &exports_};
  KioskScreens screens_;
  std::array<Skeleton, kMaxSensors> fused_{};  // the fused set, each in its own frame

  kiosk::State lastState_ = kiosk::State::Idle;
  std::uint32_t inputsLost_ = 0;  // inputs whose device is gone (an unplugged button)
  std::int64_t lastDrawUs_ = 0;
  std::int64_t lastShownUs_ = 0;
  std::int64_t lastFedUs_ = -1'000'000'000;
  std::int64_t lastFedNs_ = 0;         // real time of the last feed (0: none yet)
  std::int64_t drawnArrivalNs_ = 0;    // arrival of the newest sensor frame in the drawn frame
  std::int64_t pendingArrivalNs_ = 0;  // the same for the frame awaiting its flip
  // The kiosk's state when the frame awaiting its flip was filled: the state may move on while
  // the render thread draws it (observers are told what the frame shows).
  kiosk::State pendingState_ = kiosk::State::Idle;
  std::int64_t fusedArrivalNs_ = 0;    // the latest fused frame's earliest arrival

  // The poll set: each descriptor's role, and for a stage's worker the stage.
  enum class FdRole : std::uint8_t { Source, Screen, Input, Stage };
  std::array<pollfd, 32> pollFds_{};
  std::array<FdRole, 32> pollRoles_{};
  std::array<PipelineStage*, 32> pollStages_{};
  bool started_ = false;
  std::int64_t stepObserverNs_ = 0;  // this step's time in the observer
};

}  // namespace tandem::loop
