#pragma once
// One assembly of the kiosk (SPEC §10; DESIGN.md "Rooms"): from a plan, the sensors, the screen
// and its renderer, the buttons and other inputs, the calibration kept in the state folder, and
// the frame loop over them. `tandem kiosk` plans it from the configuration, `tandem demo` and the
// end-to-end tests from two virtual Kinects and a script; each then runs the loop its own way.
// \context assemble() on the thread that then runs the loop; the screen is drawn on a render
// thread of its own (app/kiosk_display.hpp).

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "app/kiosk_buttons.hpp"
#include "app/kiosk_display.hpp"
#include "calibration/calibration_store.hpp"
#include "loop/frame_loop.hpp"
#include "sources/sensor_set.hpp"

namespace tandem::app {

struct KioskPlan {
  std::vector<config::SensorConfig> sensors;
  sources::SceneOptions scene;  // the virtual person and sensors, where the sensors are virtual
  DisplayPlan display;
  int everyNth = 0;  // with a PNG tap: every Nth frame shown is written (0: none)
  std::optional<config::InputsConfig> buttons;  // nullopt: no buttons
  std::vector<loop::InputPort*> inputs;         // before the buttons (signals, a script)
  // The calibration kept in <calibrationDir>, reused while the same sensors sit unmoved on the
  // same ports, stored anew whenever calibration succeeds ("" : none kept).
  std::string calibrationDir;
  loop::LoopSettings settings;
  // The ports that are the caller's (any may be null): told of states and frames shown after the
  // assembly's own observer, watchdog, journal, session writer, roster.
  loop::LoopObserver* observer = nullptr;
  loop::WatchdogPort* watchdog = nullptr;
  service::LogQueue* log = nullptr;
  store::SessionWriter* sessions = nullptr;
  store::RosterWatch* roster = nullptr;
  store::ExportWatch* exports = nullptr;  // what a stick's export did, for the screen
  speech::SpeechPort* speech = nullptr;    // speaks the session's cues (null: no sound)
  std::int64_t profileId = store::kGuestProfileId;
};

class Kiosk {
 public:
  // routines: the library, which outlives the kiosk. report: what the journal (or the terminal)
  // is told while assembling.
  static Result<std::unique_ptr<Kiosk>> assemble(loop::Clock& clock,
                                                 std::span<const Routine> routines, KioskPlan plan,
                                                 const Report& report);
  ~Kiosk();
  Kiosk(const Kiosk&) = delete;
  Kiosk& operator=(const Kiosk&) = delete;

  loop::FrameLoop& loop() noexcept { return *loop_; }
  sources::SensorSet& sensors() noexcept { return sensors_; }
  KioskDisplay& display() noexcept { return displayOf(*screen_); }

 private:
  // With virtual sensors the kiosk watches a virtual person, who exercises during sessions; a
  // tapped off-screen kiosk writes every Nth frame. The plan's observer is told first.
  class Observer final : public loop::LoopObserver {
   public:
    void onState(kiosk::State from, kiosk::State to, std::int64_t nowUs) noexcept override;
    void onShown(std::uint64_t frame, kiosk::State state) noexcept override;
    loop::LoopObserver* next = nullptr;
    sources::Scene* scene = nullptr;
    PngTap* tap = nullptr;
    int everyNth = 0;
  };

  Kiosk() = default;
  void reuseCalibration(const Report& report);

  sources::SensorSet sensors_;
  std::unique_ptr<loop::ThreadedScreen> screen_;  // the display, on its render thread
  std::vector<std::unique_ptr<loop::ButtonPort>> buttons_;
  std::vector<loop::InputPort*> inputs_;
  Observer observer_;
  std::optional<calibration::CalibrationStore> calibrationStore_;
  std::unique_ptr<loop::FrameLoop> loop_;
};

}  // namespace tandem::app
