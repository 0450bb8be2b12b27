#pragma once
// The kiosk's screens filled from the loop's state (SPEC §10): idle (routines, profiles),
// calibration, countdown, session, result, messages and the technician's. Every string and vector
// of the six screens is given its room in reserve(); filling assigns within it (text longer than
// the room is cut), so a frame allocates nothing.
// \context reserve() at create (allocates); fill() and current() from the loop.

#include <array>
#include <string>
#include <vector>

#include "display/screens.hpp"
#include "display/view_angle.hpp"
#include "loop/calibration_stage.hpp"
#include "loop/cue_stage.hpp"
#include "loop/export_notice_stage.hpp"
#include "loop/recording_stage.hpp"
#include "loop/sensor_intake.hpp"
#include "loop/session_grading_stage.hpp"
#include "loop/session_keeper.hpp"
#include "loop/stage.hpp"
#include "loop/voting_stage.hpp"

namespace tandem::loop {

// What the screens show, read from the stages that hold it.
struct ScreenInputs {
  const SensorIntake& sensors;
  const CalibrationStage& calibration;
  const VotingStage& voting;
  const SessionGradingStage& grading;
  SessionKeeper& sessions;
  const RecordingStage& recording;
  const CueStage& cues;
  const ExportNoticeStage& exports;
};

class KioskScreens {
 public:
  KioskScreens(const LoopContext& loop, ScreenInputs in) : loop_(loop), in_(in) {}
  void reserve();
  // The screen of the kiosk's state now, filled in place.
  const display::Screen& fill(std::int64_t nowUs) noexcept;
  const display::Screen& current() const noexcept { return screens_[current_]; }

 private:
  void fillIdle() noexcept;
  void fillCalibration(std::int64_t nowUs) noexcept;
  void fillCountdown(std::int64_t nowUs) noexcept;
  void fillSession(std::int64_t nowUs) noexcept;
  // Turns the session view toward the angle that shows the movement of r's step (of all of r
  // where it has no steps) (display/view_angle.hpp).
  void aimViewAt(const Routine& r, std::size_t step, std::int64_t nowUs) noexcept;
  void fillResult() noexcept;
  void fillMessage() noexcept;
  void fillExportMessage(display::MessageScreen& s) noexcept;
  void fillScoring() noexcept;
  void fillTechnician(std::int64_t nowUs) noexcept;

  display::ViewYawEase viewYaw_;  // the session view, turning to each step's angle
  // The step it was last aimed for (0 for a routine without steps: the whole of it), or none.
  static constexpr std::size_t kNoViewStep = static_cast<std::size_t>(-1);
  std::size_t viewStep_ = kNoViewStep;
  std::int64_t viewSessionUs_ = -1;  // the session the view was aimed for (its start)
  const LoopContext& loop_;
  ScreenInputs in_;
  std::array<display::Screen, 6> screens_;
  std::size_t current_ = 0;
  std::vector<std::string> spareLimbNames_;     // result screen strings not shown now
  std::vector<std::string> spareProfileNames_;  // idle screen strings not shown now
};

}  // namespace tandem::loop
