// `tandem kiosk [--config FILE] [--state DIR]`: the service (SPEC §10). Reads the configuration,
// opens the sensors, the routine library, the screen and the buttons, sets up real time where
// configured, and runs the frame loop until SIGTERM or SIGINT; tells systemd it is ready and feeds
// its watchdog only while frames reach the screen. Startup failures exit 1 with the reason; the
// service manager restarts it.

#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "calibration/calibration_store.hpp"
#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/state_options.hpp"
#include "demo/demo_scene.hpp"
#include "demo/png_tap.hpp"
#include "display/kms_backend.hpp"
#include "display/offscreen_backend.hpp"
#include "display/renderer.hpp"
#include "input/button_inputs.hpp"
#include "kinect/usb.hpp"
#include "loop/button_port.hpp"
#include "loop/frame_loop.hpp"
#include "loop/gl_screen.hpp"
#include "loop/kinect_source.hpp"
#include "loop/realtime.hpp"
#include "loop/replay_source.hpp"
#include "routines/library.hpp"
#include "service/log_queue.hpp"
#include "service/watchdog.hpp"
#include "speech/speech_setup.hpp"
#include "store/roster_watch.hpp"
#include "store/session_db.hpp"
#include "store/session_writer.hpp"

namespace tandem::cli {

namespace {

using service::LogLevel;

// SIGTERM and SIGINT through a signalfd in the loop's poll: blocked for every thread (they are
// blocked before any is started), read by the loop thread only.
class SignalPort final : public loop::InputPort {
 public:
  SignalPort() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGINT);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    fd_ = signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
  }
  ~SignalPort() override {
    if (fd_ >= 0) close(fd_);
  }
  int fd() const noexcept override { return fd_; }
  bool next(std::int64_t, kiosk::ButtonEvent&) noexcept override {
    signalfd_siginfo info{};
    while (read(fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) quit.store(true);
    return false;
  }
  std::atomic<bool> quit{false};

 private:
  int fd_ = -1;
};

class ServiceWatchdog final : public loop::WatchdogPort {
 public:
  ServiceWatchdog(service::Watchdog& w, const loop::Clock& c) : w_(w), c_(c) {}
  void ready() noexcept override { w_.ready(); }
  void feed() noexcept override { w_.feed(c_.nowUs()); }
  void stopping() noexcept override { w_.stopping(); }

 private:
  service::Watchdog& w_;
  const loop::Clock& c_;
};

// With virtual sensors the kiosk watches a virtual person, who exercises during sessions; an
// off-screen kiosk writes every Nth frame to its folder.
class KioskObserver final : public loop::LoopObserver {
 public:
  KioskObserver(demo::Scene* scene, demo::PngTap* tap, int everyNth)
      : scene_(scene), tap_(tap), every_(everyNth) {}
  void onState(kiosk::State, kiosk::State to, std::int64_t nowUs) noexcept override {
    if (!scene_) return;
    if (to == kiosk::State::Session) scene_->person().begin(static_cast<double>(nowUs) * 1e-6);
    if (to == kiosk::State::Scoring) scene_->person().standStill();
  }
  void onShown(std::uint64_t frame, kiosk::State) noexcept override {
    if (!tap_ || every_ <= 0 || frame % static_cast<std::uint64_t>(every_) != 0) return;
    char name[32];
    std::snprintf(name, sizeof name, "frame-%06llu.png", static_cast<unsigned long long>(frame));
    tap_->capture(name);
  }

 private:
  demo::Scene* scene_;
  demo::PngTap* tap_;
  int every_;
};

}  // namespace

int runKiosk(std::span<const std::string_view> args) {
  CommandLine line("kiosk", "The kiosk service: sensors, buttons, screen, until SIGTERM.");
  StateArgs state;
  addStateOptions(line, state);
  if (auto exit = line.parse(args)) return *exit;
  auto opts = loadStateOptions(state);
  if (!opts) {
    std::fprintf(stderr, "tandem kiosk: %s\n", opts.error().message.c_str());
    return kExitBadInput;
  }
  const config::Config& cfg = opts->config;

  SignalPort signals;  // first: before any thread starts
  service::LogQueue logQueue(512);
  service::LogDrain log(logQueue, service::defaultLogSink());
  auto failed = [&](const std::string& why) {
    log.write(LogLevel::Error, why);
    return kExitFailure;
  };

  loop::SteadyClock clock;
  // The routine library: the shipped folder, then the box's own.
  auto lib =
      routines::loadLibrary(routines::libraryFolders(cfg.paths.routinesDir, cfg.paths.stateDir));
  for (const auto& p : lib.refused)
    log.write(LogLevel::Warning, "routine " + p.path.string() + " refused: " + p.reason);
  if (lib.routines.empty())
    return failed("no routine in " + cfg.paths.routinesDir + " or " + cfg.paths.stateDir +
                  "/routines");
  std::vector<Routine> routineList;
  for (auto& e : lib.routines) routineList.push_back(e.routine);

  // Sensors in the order of the configuration; the first is the main sensor.
  std::shared_ptr<kinect::UsbContext> usb;
  std::vector<std::unique_ptr<loop::FrameSource>> owned;
  std::vector<std::string> virtualPlacements;
  for (const auto& s : cfg.sensors) {
    if (s.kind == config::SensorKind::Virtual)
      virtualPlacements.push_back(s.placement.empty() ? "front" : s.placement);
  }
  std::unique_ptr<demo::Scene> scene;
  if (!virtualPlacements.empty()) {
    demo::SceneOptions so;
    so.placements = virtualPlacements;
    auto sc = demo::Scene::create(clock, so);
    if (!sc) return failed(sc.error().message);
    scene = std::move(*sc);
  }
  std::vector<loop::FrameSource*> sources;
  std::size_t nextVirtual = 0;
  for (std::size_t i = 0; i < cfg.sensors.size(); ++i) {
    const auto& s = cfg.sensors[i];
    if (s.kind == config::SensorKind::Virtual) {
      sources.push_back(&scene->sensor(nextVirtual++));
    } else if (s.kind == config::SensorKind::Replay) {
      auto r = loop::openReplay(s.path, clock, true);
      if (!r) return failed("sensors[" + std::to_string(i) + "]: " + r.error().message);
      for (auto& src : *r) {
        sources.push_back(src.get());
        owned.push_back(std::move(src));
      }
    } else {
      if (!usb) {
        auto u = kinect::UsbContext::create();
        if (!u) return failed(u.error().message);
        usb = *u;
      }
      auto devices = usb->enumerate();
      if (!devices) return failed(devices.error().message);
      const kinect::DeviceDescription* pick = nullptr;
      for (const auto& d : *devices) {
        bool taken = false;
        for (const auto* src : sources)
          taken = taken || (src->info().serial == d.serial && src->info().bus == d.bus);
        if (!taken && (s.serial.empty() || s.serial == d.serial)) {
          pick = &d;
          break;
        }
      }
      if (!pick) {
        return failed("sensors[" + std::to_string(i) + "]: no Kinect v1" +
                      (s.serial.empty() ? std::string() : " with serial " + s.serial) +
                      " on the USB bus");
      }
      auto k = usb->open(*pick);
      if (!k) return failed("Kinect on " + pick->bus + ": " + k.error().message);
      owned.push_back(std::make_unique<loop::KinectSource>(std::move(*k)));
      sources.push_back(owned.back().get());
    }
  }

  // The screen.
  std::unique_ptr<display::Backend> backend;
  display::OffscreenBackend* offscreen = nullptr;
  if (cfg.screen.kind == config::ScreenKind::Kms) {
    display::KmsConfig kc;
    kc.mode = {cfg.screen.width, cfg.screen.height};
    auto kms = display::KmsBackend::create(kc);
    if (!kms) return failed("screen: " + kms.error().message);
    log.write(LogLevel::Info, "screen: " + (*kms)->describe());
    backend = std::move(*kms);
  } else {
    auto off = display::OffscreenBackend::create({cfg.screen.width > 0 ? cfg.screen.width : 1280,
                                                  cfg.screen.height > 0 ? cfg.screen.height : 720});
    if (!off) return failed("screen: " + off.error().message);
    offscreen = off->get();
    backend = std::move(*off);
  }
  display::RendererOptions ro;
  ro.palette = cfg.grading.palette;
  auto renderer = display::Renderer::create(backend->size(), ro);
  if (!renderer) return failed("renderer: " + renderer.error().message);
  loop::GlScreen screen(*backend, **renderer);
  std::unique_ptr<demo::PngTap> tap;
  if (offscreen && !cfg.screen.outDir.empty())
    tap = std::make_unique<demo::PngTap>(*offscreen, cfg.screen.outDir);

  // The buttons: every configured backend; one that cannot open is reported and left out.
  const ButtonTiming timing{cfg.inputs.gpio.debounceMs * 1000LL,
                            cfg.inputs.gpio.longPressMs * 1000LL};
  std::vector<std::unique_ptr<loop::ButtonPort>> buttons;
  if (cfg.inputs.gpio.enabled) {
    input::GpioOptions g;
    g.chip = cfg.inputs.gpio.chip;
    g.activeLow = cfg.inputs.gpio.activeLow;
    if (cfg.inputs.gpio.startLine >= 0)
      g.lines.push_back({Button::Start, static_cast<unsigned>(cfg.inputs.gpio.startLine)});
    if (cfg.inputs.gpio.calibrateLine >= 0)
      g.lines.push_back({Button::Calibrate, static_cast<unsigned>(cfg.inputs.gpio.calibrateLine)});
    if (cfg.inputs.gpio.nextLine >= 0)
      g.lines.push_back({Button::Next, static_cast<unsigned>(cfg.inputs.gpio.nextLine)});
    auto in = input::openGpioButtons(g);
    if (in)
      buttons.push_back(std::make_unique<loop::ButtonPort>(std::move(*in), timing, clock));
    else
      log.write(LogLevel::Warning, "GPIO buttons: " + in.error().message);
  }
  if (!cfg.inputs.evdev.device.empty()) {
    input::EvdevOptions e;
    e.device = cfg.inputs.evdev.device;
    e.keys = {{Button::Start, cfg.inputs.evdev.startKey},
              {Button::Calibrate, cfg.inputs.evdev.calibrateKey},
              {Button::Next, cfg.inputs.evdev.nextKey}};
    auto in = input::openEvdevButtons(e);
    if (in)
      buttons.push_back(std::make_unique<loop::ButtonPort>(std::move(*in), timing, clock));
    else
      log.write(LogLevel::Warning, "evdev keys: " + in.error().message);
  }
  if (cfg.inputs.stdinKeys)
    buttons.push_back(
        std::make_unique<loop::ButtonPort>(input::stdinButtons(0, timing), timing, clock));
  if (buttons.empty())
    log.write(LogLevel::Warning, "no button works: the kiosk cannot be started by anyone");
  std::vector<loop::InputPort*> inputs{&signals};
  for (auto& b : buttons) inputs.push_back(b.get());

  service::Watchdog watchdog;
  ServiceWatchdog dog(watchdog, clock);
  KioskObserver cue(scene.get(), tap.get(), cfg.screen.everyNth);

  // The stored calibration, reused while the same sensors sit on the same ports, unmoved; a new
  // one is stored (atomically, on the calibration worker's thread) whenever calibration succeeds.
  calibration::CalibrationStore store(cfg.paths.stateDir);
  std::vector<SensorIdentity> identities;
  std::vector<std::optional<Vec3>> gravities;
  for (const auto* src : sources) {
    identities.push_back({src->info().serial, src->info().bus, src->gravity()});
    gravities.push_back(src->gravity());
  }
  // The identities as the calibration found the sensors: their gravity then, not at start.
  auto storeCalibration = [&store, &log, identities](
                              const Calibration& c,
                              std::span<const std::optional<Vec3>> gravityThen) {
    std::vector<SensorIdentity> now = identities;
    for (std::size_t s = 0; s < now.size() && s < gravityThen.size(); ++s)
      now[s].gravity = gravityThen[s];
    StoredCalibration sc{static_cast<std::int64_t>(std::time(nullptr)), now, c};
    if (auto ok = store.save(sc); !ok)
      log.write(LogLevel::Warning, "calibration not stored: " + ok.error().message);
  };

  loop::LoopSettings settings;
  settings.movedDegrees = kDefaultMaxTiltDeg;
  settings.dtwWindow = cfg.grading.window;
  settings.feedback = cfg.grading.feedback;
  if (watchdog.watchdogEnabled())
    settings.watchdogWindowUs = std::min<std::int64_t>(1'000'000, watchdog.intervalUs() / 2);
  // Every finished session goes to <state>/sessions.db on the writer's thread (SPEC §8). Without
  // a database the kiosk still coaches; the journal says why nothing is kept.
  auto sessions = store::SessionWriter::start(store::sessionDbPath(cfg.paths.stateDir));
  if (!sessions)
    log.write(LogLevel::Error, "sessions will not be stored: " + sessions.error().message);

  // The profiles for the idle screen, reloaded off the loop when `tandem users` changes them;
  // takes of the technician mode go to the box's own routine folder.
  std::unique_ptr<store::RosterWatch> roster;
  if (sessions) {
    auto r =
        store::RosterWatch::start(store::sessionDbPath(cfg.paths.stateDir), cfg.paths.stateDir);
    if (r)
      roster = std::move(*r);
    else
      log.write(LogLevel::Warning, "profiles not offered: " + r.error().message);
  }
  settings.nextButton = (cfg.inputs.gpio.enabled && cfg.inputs.gpio.nextLine >= 0) ||
                        !cfg.inputs.evdev.device.empty() || cfg.inputs.stdinKeys;
  settings.recordFolder = cfg.paths.stateDir + "/routines";

  // The cues spoken on the box's sound device; without one the journal says so, once.
  const speech::Voice voice = speech::openVoice(cfg.speech, clock, log);

  loop::LoopPorts ports;
  ports.sources = sources;
  ports.screen = &screen;
  ports.inputs = inputs;
  ports.watchdog = &dog;
  ports.observer = &cue;
  ports.log = &logQueue;
  ports.storeCalibration = storeCalibration;
  ports.sessions = sessions ? sessions->get() : nullptr;
  ports.roster = roster.get();
  ports.speech = voice.speaker.get();
  auto fl = loop::FrameLoop::create(clock, ports, routineList, settings);
  if (!fl) return failed(fl.error().message);
  if (auto reused = store.reuse(identities); reused) {
    (*fl)->restoreCalibration(*reused, gravities);
    log.write(LogLevel::Info, "calibration reused from " + store.path());
  } else {
    log.write(LogLevel::Info, "calibration not reused: " + reused.error().message);
  }

  const auto rt = loop::applyRealtime(cfg.realtime.schedFifoPriority, cfg.realtime.mlockall);
  for (const auto& m : rt.messages)
    log.write(rt.fifo || rt.locked ? LogLevel::Info : LogLevel::Warning, m);
  if (auto s = (*fl)->start(); !s) return failed(s.error().message);
  log.write(LogLevel::Notice, "kiosk running: " + std::to_string(sources.size()) + " sensors, " +
                                  std::to_string(routineList.size()) + " routines");
  while (!signals.quit.load()) (*fl)->step();
  (*fl)->stop();
  log.write(LogLevel::Notice,
            "kiosk stopped after " + std::to_string((*fl)->counters().shown) + " frames");
  return kExitOk;
}

}  // namespace tandem::cli
