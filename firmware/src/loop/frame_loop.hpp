#pragma once
// The frame loop (SPEC §1, DESIGN.md "Data flow" and "Threads"): one thread, one poll() over the
// sensors' frame-ready descriptors, the screen's completion, the inputs, the calibration worker
// and the clock's timer; per sensor frame: body tracking -> pairing by timestamp -> calibration
// (collecting) -> voting -> grading -> the kiosk's screen, drawn and submitted without waiting
// for the flip. The kiosk state machine (kiosk/kiosk_machine.hpp) decides what the screen shows.
//
// Memory: everything is sized in create() from the sources, the routines (the longest) and the
// settings; step() allocates nothing and never blocks on anything but the poll (sources render
// on their own threads, the calibration solve and its store run on a worker). Errors on the frame
// path are counted, never thrown.
//
// Budget (SPEC §11): well under one frame period (33 ms) per frame, most of it the renderer on
// llvmpipe; latency from a sensor frame's completion to its flip under one period.
// \context create(), start(), stop() from the control thread; step() and run() from the loop
// thread; the accessors from the loop thread or after it stopped.

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/calibration.hpp"
#include "core/routine.hpp"
#include "core/routine_file.hpp"
#include "core/voting.hpp"
#include "display/screens.hpp"
#include "display/view_angle.hpp"
#include "kiosk/kiosk_machine.hpp"
#include "loop/calibration_worker.hpp"
#include "loop/clock.hpp"
#include "loop/frame_source.hpp"
#include "loop/grading_stage.hpp"
#include "loop/grading_worker.hpp"
#include "loop/loop_ports.hpp"
#include "loop/pairing.hpp"
#include "loop/recording_saver.hpp"
#include "loop/stage_timing.hpp"
#include "loop/tracking_stage.hpp"
#include "record/routine_recorder.hpp"
#include "service/log_queue.hpp"
#include "store/roster_watch.hpp"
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
  WatchdogPort* watchdog = nullptr;                          // may be null
  LoopObserver* observer = nullptr;                          // may be null
  // Stores each calibration the loop installed, with each sensor's gravity then; on the worker,
  // may be empty.
  CalibrationWorker::Store storeCalibration;
  service::LogQueue* log = nullptr;  // fixed records, drained off the loop; may be null
  // Stores every finished session off the loop (SPEC §8) and gives back the trend; may be null.
  store::SessionWriter* sessions = nullptr;
  // Who trains when there is no roster (the result's trend is theirs).
  std::int64_t profileId = store::kGuestProfileId;
  // The profiles picked on the idle screen (SPEC §10), kept current off the loop; may be null.
  // With a roster the first pick is the one last picked (kept in the state folder).
  store::RosterWatch* roster = nullptr;
};

struct LoopCounters {
  std::uint64_t iterations = 0;
  std::uint64_t fused = 0;   // fused frames made
  std::uint64_t shown = 0;   // screen frames on the screen
  std::uint64_t drawn = 0;   // screen frames submitted
  std::uint64_t graded = 0;  // frames pushed to grading
  std::uint64_t pollErrors = 0;
  std::uint64_t inputLosses = 0;  // button inputs unplugged
  std::uint64_t abandoned = 0;    // sessions ended unstored: nobody in view
  std::uint64_t pausedFrames = 0;  // session frames not graded: nobody in view
  std::uint64_t watchdogFeeds = 0;
  // The longest step (from the poll's return to the next wait), and the longest time between two
  // watchdog feeds, in real time (CLOCK_MONOTONIC, also under SimulatedClock), microseconds.
  std::int64_t longestStepUs = 0;
  std::int64_t watchdogMaxGapUs = 0;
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
};

class FrameLoop {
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
  const std::optional<Calibration>& calibration() const noexcept { return calibration_; }
  const SessionOutcome& lastSession() const noexcept { return outcome_; }
  // The last take of the technician mode, once saved or refused (ok, where, or why not).
  const SavedTake& lastTake() const noexcept { return take_; }
  const GradingStage& grading() const noexcept { return grading_; }
  const display::Screen& currentScreen() const noexcept;
  std::uint32_t presentMask() const noexcept { return kiosk_.present(); }
  const Skeleton& userInBodyFrame() const noexcept { return user_; }
  // During a session: nobody has been in view for absentPauseUs (grading waits).
  bool pausedForAbsence(std::int64_t nowUs) const noexcept;
  std::int64_t profileId() const noexcept { return profileId_; }  // who trains now

 private:
  FrameLoop(Clock& clock, LoopPorts ports, std::span<const Routine> routines,
            const LoopSettings& s);
  Result<void> configure();

  std::size_t buildPollSet(std::int64_t nowUs, std::int64_t& deadlineUs) noexcept;
  std::int64_t redrawDueUs() const noexcept;
  void takeFrames(std::int64_t nowUs) noexcept;
  void checkPresence(std::int64_t nowUs) noexcept;
  void voidCalibration(std::size_t sensor, const char* why, std::int64_t nowUs) noexcept;
  void processFused(std::int64_t nowUs) noexcept;
  void apply(kiosk::Actions a, std::int64_t nowUs) noexcept;
  void handleCalibrationResult(std::int64_t nowUs) noexcept;
  void endSession() noexcept;
  void handleGradingDone(std::int64_t nowUs) noexcept;
  void handOverGrading() noexcept;
  void storeSession() noexcept;
  void takeRoster() noexcept;
  void checkInputs(std::int64_t nowUs) noexcept;
  void handleSavedTake(std::int64_t nowUs) noexcept;
  void fillTechnician(std::int64_t nowUs) noexcept;
  void draw(std::int64_t nowUs) noexcept;
  void frameShown(std::int64_t nowUs) noexcept;
  void feedWatchdog(std::int64_t nowUs) noexcept;
  bool sensorSeesUser(const Skeleton& s) const noexcept;

  // Screens (frame_loop_screens.cpp): filled in place within capacities reserved at configure.
  void reserveScreens();
  const display::Screen& fillScreen(std::int64_t nowUs) noexcept;
  void fillIdle() noexcept;
  void fillCalibration(std::int64_t nowUs) noexcept;
  void fillCountdown(std::int64_t nowUs) noexcept;
  void fillSession(std::int64_t nowUs) noexcept;
  // Turns the session view toward the angle that shows the movement of r's step (of all of r
  // where it has no steps) (display/view_angle.hpp).
  void aimViewAt(const Routine& r, std::size_t step, std::int64_t nowUs) noexcept;
  void fillResult() noexcept;
  void fillMessage() noexcept;
  void fillScoring() noexcept;

  Clock& clock_;
  LoopPorts ports_;
  std::span<const Routine> routines_;
  LoopSettings settings_;
  std::size_t sensors_ = 0;

  std::vector<SensorFrame> frames_;  // one per sensor, sized at configure
  std::vector<TrackingStage> tracking_;
  std::array<Skeleton, kMaxSensors> perSensor_{};  // the fused set, each in its own frame
  std::array<Skeleton, kMaxSensors> inMain_{};     // the same in the main sensor's frame
  std::array<Skeleton, kMaxSensors> lastSeen_{};   // each sensor's latest (calibration screen)
  std::array<std::int64_t, kMaxSensors> lastFrameUs_{};
  std::array<std::size_t, kMaxSensors> seenFrames_{};  // calibration: frames that saw the user
  std::array<std::optional<Vec3>, kMaxSensors> gravityAtCalibration_{};
  std::uint32_t usable_ = 0;  // sensors whose calibration holds (not moved since)
  std::uint32_t inputsLost_ = 0;  // inputs whose device is gone (an unplugged button)
  FramePairing pairing_;

  std::optional<Calibrator> calibrator_;
  std::unique_ptr<CalibrationWorker> worker_;
  std::optional<Calibration> calibration_;
  float lastResidualMm_ = 0;
  std::string calibrationReason_;
  VotingSolver voting_;
  Skeleton user_;  // voted, in the body frame
  bool haveUser_ = false;
  std::int64_t personSeenUs_ = 0;  // the last fused frame in which any joint was tracked
  GradingStage grading_;
  // Closes sessions and selects routines off the loop; grading_ is the worker's while busy().
  std::unique_ptr<GradingWorker> gradingWorker_;
  bool finishWanted_ = false, selectWanted_ = false;  // to hand over once the worker is free
  std::size_t selected_ = 0;
  SessionOutcome outcome_;
  std::vector<std::string> routineHashes_;  // contentHash() of each routine, made at create
  std::int64_t sessionStartUnixMs_ = 0, sessionStartUs_ = 0, sessionEndUs_ = 0;
  store::ProgressSnapshot progress_;  // the trend of the last stored session, copied on the loop
  std::vector<float> costHistory_;    // this routine's sessions since start (capacity fixed)
  std::vector<std::string> spareLimbNames_;  // result screen strings not shown now
  store::RosterSnapshot roster_;             // the loop's copy (count 0: no roster)
  std::int64_t profileId_ = store::kGuestProfileId;
  std::vector<std::string> spareProfileNames_;  // idle screen strings not shown now

  record::RoutineRecorder recorder_;       // technician mode: the take, in fixed storage
  std::unique_ptr<RecordingSaver> saver_;  // null: no technician mode
  SavedTake take_;
  std::int64_t recordStartUs_ = 0;

  kiosk::KioskMachine kiosk_;
  kiosk::State lastState_ = kiosk::State::Idle;

  std::array<display::Screen, 6> screens_;
  display::ViewYawEase viewYaw_;  // the session view, turning to each step's angle
  // The step it was last aimed for (0 for a routine without steps: the whole of it), or none.
  static constexpr std::size_t kNoViewStep = static_cast<std::size_t>(-1);
  std::size_t viewStep_ = kNoViewStep;
  std::size_t current_ = 0;
  bool dirty_ = true;
  std::int64_t lastDrawUs_ = 0;
  std::int64_t lastShownUs_ = 0;
  std::int64_t lastFedUs_ = -1'000'000'000;
  std::int64_t lastFedNs_ = 0;  // real time of the last feed (0: none yet)
  std::int64_t drawnArrivalNs_ = 0;    // arrival of the newest sensor frame in the drawn frame
  std::int64_t pendingArrivalNs_ = 0;  // the same for the frame awaiting its flip
  std::int64_t fusedArrivalNs_ = 0;    // the latest fused frame's earliest arrival

  std::array<pollfd, 32> pollFds_{};
  enum class FdRole : std::uint8_t { Source, Screen, Input, Worker, Saver, Grading };
  std::array<FdRole, 32> pollRoles_{};
  LoopTimings timings_;
  LoopCounters counters_;
  bool started_ = false;
};

}  // namespace tandem::loop
