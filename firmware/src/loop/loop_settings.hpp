#pragma once
// What the frame loop is built from and what it reports: its settings, its ports (sensors, screen,
// inputs, watchdog, stores), its counters and the outcome of the last session.
// \context settings and ports are given at create(); counters and outcome are written by the loop
// thread and read from it or after it stopped.

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "core/calibration.hpp"
#include "core/routine_file.hpp"
#include "core/sensor.hpp"
#include "kiosk/kiosk_machine.hpp"
#include "loop/calibration_worker.hpp"
#include "loop/loop_ports.hpp"
#include "service/log_queue.hpp"
#include "speech/spoken_cue.hpp"
#include "store/export_watch.hpp"
#include "store/roster_watch.hpp"
#include "store/session_reps.hpp"
#include "store/session_writer.hpp"

namespace tandem::loop {

struct LoopSettings {
  std::int64_t framePeriodUs = 33'333;  // 30 Hz (SPEC §1)
  std::int64_t pairingWaitUs =
      16'667;  // half a period: a late sensor holds the others back no more
  // No frame for this long: the sensor is lost. An unplugged Kinect says so at once (its state);
  // this catches a source gone silent, and is long (30 frames) so that a busy machine starving a
  // source's thread for a few hundred milliseconds is not taken for an unplug.
  std::int64_t lostAfterUs = 1'000'000;
  std::size_t calibrationFrames = 60;  // about two seconds (SPEC §5)
  std::size_t minTrackedJoints = 15;   // a sensor "sees" the user for calibration with this many
  std::size_t dtwWindow = 0;           // 0: full width
  float movedDegrees = 3.0f;  // gravity turned by more: the sensor moved, its calibration is void
  std::int64_t watchdogWindowUs = 1'000'000;  // fed while a frame reached the screen this recently
  // Nobody in view (no joint tracked by any sensor) during a session: grading pauses after
  // absentPauseUs (a second: a person stepping behind another is not paused at once) and the
  // session ends unstored after absentEndUs (long enough to fetch a towel, short enough that a
  // walked-away session does not run out its routine). Chosen, not measured.
  std::int64_t absentPauseUs = 1'000'000;
  std::int64_t absentEndUs = 15'000'000;
  bool feedback = true;
  bool nextButton = true;  // false: only start (and calibrate): the idle screen asks nothing
  std::int64_t sessionLimitUs = 0;  // 0: the routine's length plus the grace
  // Technician mode (SPEC §9): takes are saved as routines into this folder, the box's own
  // (<state>/routines); "" : no technician mode. A take holds at most recordMaxFrames (the
  // routine file's limit, 10 minutes; the storage is allocated at create when the mode is on).
  std::string recordFolder;
  std::size_t recordMaxFrames = kMaxRoutineFrames;
  kiosk::Timings timings;
  CalibrationOptions calibration;
};

struct LoopPorts {
  std::span<FrameSource* const> sources;  // the first is the main sensor
  ScreenSink* screen = nullptr;
  std::span<InputPort* const> inputs;
  WatchdogPort* watchdog = nullptr;  // may be null
  LoopObserver* observer = nullptr;  // may be null
  // Stores each calibration the loop installed, with the identities of the sensors it was made
  // with (serial, port, gravity when its solve was asked); on the worker, may be empty.
  CalibrationWorker::Store storeCalibration;
  service::LogQueue* log = nullptr;  // fixed records, drained off the loop; may be null
  // Stores every finished session off the loop (SPEC §8) and gives back the trend; may be null.
  store::SessionWriter* sessions = nullptr;
  // Who trains when there is no roster (the result's trend is theirs).
  std::int64_t profileId = store::kGuestProfileId;
  // The profiles picked on the idle screen (SPEC §10), kept current off the loop; may be null.
  // With a roster the first pick is the one last picked (kept in the state folder).
  store::RosterWatch* roster = nullptr;
  // The stick exports' outcomes (count, sealed or not, or why not), read off the loop; may be null.
  store::ExportWatch* exports = nullptr;
  // Speaks the session's cues on its own thread (speech/speaker.hpp); may be null (no sound).
  speech::SpeechPort* speech = nullptr;
};

struct LoopCounters {
  std::uint64_t iterations = 0;
  std::uint64_t fused = 0;   // fused frames made
  std::uint64_t shown = 0;   // screen frames on the screen
  std::uint64_t drawn = 0;   // screen frames submitted
  std::uint64_t graded = 0;  // frames pushed to grading
  std::uint64_t pollErrors = 0;
  std::uint64_t inputLosses = 0;   // button inputs unplugged
  std::uint64_t abandoned = 0;     // sessions ended unstored: nobody in view
  std::uint64_t pausedFrames = 0;  // session frames not graded: nobody in view
  std::uint64_t watchdogFeeds = 0;
  // The longest step (from the poll's return to the next wait), and the longest time between two
  // watchdog feeds, in real time (CLOCK_MONOTONIC, also under SimulatedClock), microseconds.
  std::int64_t longestStepUs = 0;
  std::int64_t watchdogMaxGapUs = 0;
  // Where the longest step went: drawing the screen (filling it, the renderer's draw and submit,
  // its observer included), the observer alone (e.g. the demo's PNG read-back), and the state.
  std::int64_t longestStepDrawUs = 0;
  std::int64_t longestStepObserverUs = 0;
  kiosk::State longestStepState = kiosk::State::Idle;
  // What the longest step cost the loop's thread in processor time, the real time it spent off
  // the processor (the run queue's where it blocked on nothing) and its voluntary context
  // switches (loop/step_meter.hpp).
  std::int64_t longestStepCpuUs = 0;
  std::int64_t longestStepOffCpuUs = 0;
  std::int64_t longestStepBlocks = 0;
  // The step that cost the most processor time, whatever the machine's load: the code's own cost.
  std::int64_t costliestStepCpuUs = 0;
  std::int64_t costliestStepWallUs = 0;
  kiosk::State costliestStepState = kiosk::State::Idle;
  std::uint64_t blockingSteps = 0;  // steps with a voluntary context switch
  std::array<std::uint64_t, kMaxSensors> framesPerSensor{};
  std::array<std::uint64_t, kMaxSensors> losses{};
};

// What the last session came to (for the result screen, the demo's summary and tests).
struct SessionOutcome {
  bool valid = false;
  float sessionCost = 0;
  std::array<std::size_t, 3> worstLimbs{};  // limb indices, worst first
  std::array<float, 3> worstScores{};       // their final scores Z
  std::size_t frames = 0;
  bool feedback = true;
  std::uint32_t sensorsLost = 0;  // sensors that were lost at some moment of it
  int score = 0;                  // 0-100 (core/coaching/session_score.hpp)
  store::SessionReps reps;        // repetitions and range of motion (loop/repetition_stage.hpp)
};

}  // namespace tandem::loop
