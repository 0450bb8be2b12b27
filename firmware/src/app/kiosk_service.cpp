#include "app/kiosk_service.hpp"

#include <signal.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <atomic>

#include "app/kiosk_assembly.hpp"
#include "loop/realtime.hpp"
#include "routines/library.hpp"
#include "service/log_queue.hpp"
#include "service/watchdog.hpp"
#include "speech/speech_setup.hpp"
#include "store/export_watch.hpp"
#include "store/roster_watch.hpp"
#include "store/session_db.hpp"
#include "store/session_writer.hpp"

namespace tandem::app {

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

DisplayPlan displayOf(const config::Config& cfg) {
  DisplayPlan d;
  if (cfg.screen.kind == config::ScreenKind::Kms) {
    d.where = DisplayPlan::Where::Attached;
    d.kms.mode = {cfg.screen.width, cfg.screen.height};
  } else {
    d.where = DisplayPlan::Where::Offscreen;
    d.offscreenSize = {cfg.screen.width > 0 ? cfg.screen.width : 1280,
                       cfg.screen.height > 0 ? cfg.screen.height : 720};
    d.pngDir = cfg.screen.outDir;
  }
  d.renderer.palette = cfg.grading.palette;
  if (cfg.screen.view == config::ScreenView::Front) d.renderer.view = display::SkeletonView::Front;
  return d;
}

}  // namespace

Result<void> runKioskService(const config::Config& cfg) {
  SignalPort signals;  // first: before any thread starts
  service::LogQueue logQueue(512);
  service::LogDrain log(logQueue, service::defaultLogSink());
  const Report report = [&log](LogLevel level, const std::string& m) { log.write(level, m); };
  auto failed = [&](const std::string& why) -> Result<void> {
    log.write(LogLevel::Error, why);
    return fail(ErrorCode::Unsupported, why);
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

  // Every finished session goes to <state>/sessions.db on the writer's thread (SPEC §8). Without
  // a database the kiosk still coaches; the journal says why nothing is kept. The profiles for
  // the idle screen are reloaded off the loop when `tandem users` changes them.
  const std::string dbPath = store::sessionDbPath(cfg.paths.stateDir);
  auto sessions = store::SessionWriter::start(dbPath);
  if (!sessions)
    log.write(LogLevel::Error, "sessions will not be stored: " + sessions.error().message);
  std::unique_ptr<store::RosterWatch> roster;
  if (sessions) {
    auto r = store::RosterWatch::start(dbPath, cfg.paths.stateDir);
    if (r)
      roster = std::move(*r);
    else
      log.write(LogLevel::Warning, "profiles not offered: " + r.error().message);
  }
  // What a stick's `tandem export` did, for the screen (it leaves <state>/export-status).
  auto exports = store::ExportWatch::start(cfg.paths.stateDir);
  if (!exports)
    log.write(LogLevel::Warning, "stick exports not shown: " + exports.error().message);

  // The cues spoken on the box's sound device; without one the journal says so, once.
  const speech::Voice voice = speech::openVoice(cfg.speech, clock, log);

  service::Watchdog watchdog;
  ServiceWatchdog dog(watchdog, clock);
  KioskPlan plan;
  plan.sensors = cfg.sensors;
  plan.display = displayOf(cfg);
  plan.everyNth = cfg.screen.everyNth;
  plan.buttons = cfg.inputs;
  plan.inputs = {&signals};
  plan.calibrationDir = cfg.paths.stateDir;
  plan.settings.movedDegrees = kDefaultMaxTiltDeg;
  plan.settings.dtwWindow = cfg.grading.window;
  plan.settings.feedback = cfg.grading.feedback;
  if (watchdog.watchdogEnabled())
    plan.settings.watchdogWindowUs = std::min<std::int64_t>(1'000'000, watchdog.intervalUs() / 2);
  plan.settings.nextButton = hasNextButton(cfg.inputs);
  // Takes of the technician mode go to the box's own routine folder.
  plan.settings.recordFolder = cfg.paths.stateDir + "/routines";
  plan.watchdog = &dog;
  plan.log = &logQueue;
  plan.sessions = sessions ? sessions->get() : nullptr;
  plan.roster = roster.get();
  plan.exports = exports ? exports->get() : nullptr;
  plan.speech = voice.speaker.get();
  auto kiosk = Kiosk::assemble(clock, routineList, std::move(plan), report);
  if (!kiosk) return failed(kiosk.error().message);
  loop::FrameLoop& fl = (*kiosk)->loop();

  const auto rt = loop::applyRealtime(cfg.realtime.schedFifoPriority, cfg.realtime.mlockall);
  for (const auto& m : rt.messages)
    log.write(rt.fifo || rt.locked ? LogLevel::Info : LogLevel::Warning, m);
  if (auto s = fl.start(); !s) return failed(s.error().message);
  log.write(LogLevel::Notice,
            "kiosk running: " + std::to_string((*kiosk)->sensors().sources.size()) + " sensors, " +
                std::to_string(routineList.size()) + " routines");
  while (!signals.quit.load()) fl.step();
  fl.stop();
  log.write(LogLevel::Notice,
            "kiosk stopped after " + std::to_string(fl.counters().shown) + " frames");
  return {};
}

}  // namespace tandem::app
