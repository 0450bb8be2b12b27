#include "app/kiosk_assembly.hpp"

#include <cstdio>
#include <ctime>

namespace tandem::app {

void Kiosk::Observer::onState(kiosk::State from, kiosk::State to, std::int64_t nowUs) noexcept {
  if (next) next->onState(from, to, nowUs);
  if (!scene) return;
  if (to == kiosk::State::Session) scene->person().begin(static_cast<double>(nowUs) * 1e-6);
  if (to == kiosk::State::Scoring) scene->person().standStill();
}

void Kiosk::Observer::onShown(std::uint64_t frame, kiosk::State state) noexcept {
  if (next) next->onShown(frame, state);
  if (!tap || everyNth <= 0 || frame % static_cast<std::uint64_t>(everyNth) != 0) return;
  char name[32];
  std::snprintf(name, sizeof name, "frame-%06llu.png", static_cast<unsigned long long>(frame));
  tap->capture(name);
}

// The render thread first (it may still be drawing a screen of the loop's), then the loop (it
// stops), then what it used.
Kiosk::~Kiosk() {
  if (screen_) screen_->stop();
}

Result<std::unique_ptr<Kiosk>> Kiosk::assemble(loop::Clock& clock,
                                               std::span<const Routine> routines, KioskPlan plan,
                                               const Report& report) {
  std::unique_ptr<Kiosk> k(new Kiosk());
  auto sensors = sources::openSensors(plan.sensors, clock, plan.scene);
  if (!sensors) return std::unexpected(sensors.error());
  k->sensors_ = std::move(*sensors);

  auto screen = openOnRenderThread(plan.display, clock);
  if (!screen) return std::unexpected(screen.error());
  k->screen_ = std::move(*screen);
  KioskDisplay& display = k->display();
  if (display.attached()) report(service::LogLevel::Info, "screen: " + display.description());
  if (!display.fallbackReason().empty()) {
    report(service::LogLevel::Info,
           "no attached screen (" + display.fallbackReason() + "): drawing off-screen");
  }

  k->inputs_ = plan.inputs;
  if (plan.buttons) k->buttons_ = openButtons(*plan.buttons, clock, report);
  for (auto& b : k->buttons_) k->inputs_.push_back(b.get());
  k->observer_.next = plan.observer;
  k->observer_.scene = k->sensors_.scene.get();
  k->observer_.tap = display.tap();
  k->observer_.everyNth = plan.everyNth;

  loop::LoopPorts ports;
  ports.sources = k->sensors_.sources;
  ports.screen = k->screen_.get();
  ports.inputs = k->inputs_;
  ports.watchdog = plan.watchdog;
  ports.observer = &k->observer_;
  ports.log = plan.log;
  ports.sessions = plan.sessions;
  ports.roster = plan.roster;
  ports.exports = plan.exports;
  ports.speech = plan.speech;
  ports.profileId = plan.profileId;
  if (!plan.calibrationDir.empty()) {
    k->calibrationStore_.emplace(plan.calibrationDir);
    // Stored under the sensors the calibration was made with, as the worker hands them over
    // (taken when the solve was asked), never under those found at start.
    ports.storeCalibration = [store = &*k->calibrationStore_, report](
                                 const Calibration& c, std::span<const SensorIdentity> madeWith) {
      StoredCalibration sc{static_cast<std::int64_t>(std::time(nullptr)),
                           {madeWith.begin(), madeWith.end()}, c};
      if (auto ok = store->save(sc); !ok)
        report(service::LogLevel::Warning, "calibration not stored: " + ok.error().message);
    };
  }
  auto loop = loop::FrameLoop::create(clock, ports, routines, plan.settings);
  if (!loop) return std::unexpected(loop.error());
  k->loop_ = std::move(*loop);
  if (k->calibrationStore_) k->reuseCalibration(report);
  return k;
}

// The stored calibration, reused while the same sensors sit on the same ports, unmoved.
void Kiosk::reuseCalibration(const Report& report) {
  std::vector<SensorIdentity> identities;
  for (const FrameSource* src : sensors_.sources) {
    SensorIdentity& id = identities.emplace_back();
    src->identityNow(id.serial, id.port);
    id.gravity = src->gravity();
  }
  auto reused = calibrationStore_->reuse(identities);
  if (!reused) {
    report(service::LogLevel::Info, "calibration not reused: " + reused.error().message);
    return;
  }
  std::vector<std::optional<Vec3>> gravities;
  for (const auto& id : identities) gravities.push_back(id.gravity);
  loop_->restoreCalibration(*reused, gravities);
  report(service::LogLevel::Info, "calibration reused from " + calibrationStore_->path());
}

}  // namespace tandem::app
