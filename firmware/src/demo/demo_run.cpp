#include "demo/demo_run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "cli/json.hpp"
#include "config/config.hpp"
#include "demo/demo_scene.hpp"
#include "demo/png_tap.hpp"
#include "demo/scripted_input.hpp"
#include "display/kms_backend.hpp"
#include "display/offscreen_backend.hpp"
#include "display/renderer.hpp"
#include "io/binary_file.hpp"
#include "loop/gl_screen.hpp"
#include "loop/virtual_routine.hpp"
#include "routines/library.hpp"
#include "speech/speech_track.hpp"
#include "store/session_db.hpp"
#include "store/session_writer.hpp"

namespace tandem::demo {

namespace {

// Follows the run: starts the virtual person at the session's start, writes PNGs, watches the
// sensor that vanishes. Everything it does per frame is fixed-size.
class DemoObserver final : public loop::LoopObserver {
 public:
  DemoObserver(Scene& scene, PngTap* tap, int everyNth)
      : scene_(scene), tap_(tap), everyNth_(everyNth) {}

  void onState(kiosk::State from, kiosk::State to, std::int64_t nowUs) noexcept override {
    (void)from;
    if (states_.size() < states_.capacity()) states_.push_back(to);
    if (to == kiosk::State::Session) {
      sessionStartUs_ = nowUs;
      if (track_) track_->setOrigin(nowUs);
      scene_.person().begin(static_cast<double>(nowUs) * 1e-6);
    }
    if (to == kiosk::State::Scoring) {
      scene_.person().standStill();
      sessionEndUs_ = nowUs;
    }
    if (to == kiosk::State::Result) resultUs_ = nowUs;
  }
  void onShown(std::uint64_t frame, kiosk::State state) noexcept override {
    if (!tap_) return;
    if (state == kiosk::State::Result && !resultWritten_) {
      resultWritten_ = tap_->capture("result.png");
    }
    if (everyNth_ > 0 && frame % static_cast<std::uint64_t>(everyNth_) == 0) {
      char name[32];
      std::snprintf(name, sizeof name, "frame-%06llu.png", static_cast<unsigned long long>(frame));
      tap_->capture(name);
    }
  }

  std::vector<kiosk::State> states_ = [] {
    std::vector<kiosk::State> v;
    v.reserve(64);
    return v;
  }();
  std::int64_t sessionStartUs_ = -1;
  std::int64_t resultUs_ = -1;
  std::int64_t sessionEndUs_ = -1;
  bool resultWritten_ = false;
  speech::SpeechTrack* track_ = nullptr;  // --audio-out: its time zero is the session's start

 private:
  Scene& scene_;
  PngTap* tap_;
  int everyNth_;
};

// The demo runs outside systemd: nothing to notify, but the loop feeds it as the kiosk's and
// measures the gaps between feeds (LoopCounters::watchdogMaxGapUs).
class UnsupervisedWatchdog final : public loop::WatchdogPort {
 public:
  void ready() noexcept override {}
  void feed() noexcept override {}
  void stopping() noexcept override {}
};

Result<Routine> readRoutine(const std::string& path) {
  auto bytes = io::readBinaryFile(path, kMaxRoutineFileBytes);
  if (!bytes) return std::unexpected(bytes.error());
  auto r = decodeRoutine(*bytes);
  if (!r) return fail(r.error().code, path + ": " + r.error().message);
  return r;
}

// The profile of that name in the state folder's database, added when there is none.
Result<std::int64_t> profileNamed(const std::string& stateDir, const std::string& name) {
  if (name.empty()) return store::kGuestProfileId;
  if (auto made = io::makeFolders(stateDir); !made) return std::unexpected(made.error());
  auto db = store::SessionDb::open(store::sessionDbPath(stateDir));
  if (!db) return std::unexpected(db.error());
  auto all = db->profiles();
  if (!all) return std::unexpected(all.error());
  for (const auto& p : *all)
    if (p.name == name) return p.id;
  auto added = db->addProfile(name);
  if (!added) return std::unexpected(added.error());
  return added->id;
}

struct Quantiles {
  double p50, p99;
};
Quantiles quantiles(const loop::Histogram& h, double scale) {
  return {h.quantile(0.5) * scale, h.quantile(0.99) * scale};
}

}  // namespace

Intrinsics halfResolution(const Intrinsics& in) {
  Intrinsics h = in;
  h.width = in.width / 2;
  h.height = in.height / 2;
  h.fx = in.fx / 2;
  h.fy = in.fy / 2;
  h.cx = (in.cx + 0.5f) / 2 - 0.5f;
  h.cy = (in.cy + 0.5f) / 2 - 0.5f;
  return h;
}

Result<DemoOutcome> runDemoSession(const DemoOptions& o, std::FILE* log) {
  DemoOutcome out;
  std::unique_ptr<loop::Clock> clock;
  if (o.fast)
    clock = std::make_unique<loop::SimulatedClock>();
  else
    clock = std::make_unique<loop::SteadyClock>();

  // The shipped routine of the exercise (installed, or this source tree's when run from a build
  // folder); failing both, the same made here by the virtual Kinect's canonical expert.
  std::vector<Routine> routines;
  std::vector<std::filesystem::path> folders;
  if (!o.routinesDir.empty()) folders.push_back(o.routinesDir);
  folders.push_back(config::kDefaultRoutinesDir);
#ifdef TANDEM_SOURCE_ROUTINES_DIR
  folders.push_back(TANDEM_SOURCE_ROUTINES_DIR);
#endif
  if (!o.routineFile.empty()) {
    auto r = readRoutine(o.routineFile);
    if (!r) return std::unexpected(r.error());
    routines.push_back(std::move(*r));
    out.routineSource = o.routineFile;
    folders.clear();
  }
  for (const auto& dir : folders) {
    const routines::Library lib = routines::loadLibrary({dir});
    if (const auto* e = lib.find(virt::exerciseName(o.exercise))) {
      routines.push_back(e->routine);
      out.routineSource = e->path.string();
      break;
    }
  }
  if (routines.empty()) {
    auto routine = loop::virtualRoutine(o.exercise);
    if (!routine) return std::unexpected(routine.error());
    routines.push_back(std::move(*routine));
    out.routineSource = "made now by the virtual Kinect";
  }

  SceneOptions so;
  so.exercise = o.exercise;
  so.mistake = o.mistake;
  so.person = o.person;
  so.intrinsics = o.sensorIntrinsics;
  so.level = o.level;
  auto scene = Scene::create(*clock, so);
  if (!scene) return std::unexpected(scene.error());

  // The attached screen when there is one, else off-screen.
  std::unique_ptr<display::Backend> backend;
  display::OffscreenBackend* offscreen = nullptr;
  if (!o.offscreenOnly) {
    auto kms = display::KmsBackend::create({});
    if (kms) {
      out.screen = (*kms)->describe();
      backend = std::move(*kms);
      out.offscreen = false;
    } else if (log) {
      std::fprintf(log, "no attached screen (%s): drawing off-screen\n",
                   kms.error().message.c_str());
    }
  }
  if (!backend) {
    auto off = display::OffscreenBackend::create(o.size);
    if (!off) return std::unexpected(off.error());
    offscreen = off->get();
    backend = std::move(*off);
  }
  auto renderer = display::Renderer::create(backend->size());
  if (!renderer) return std::unexpected(renderer.error());
  loop::GlScreen screen(*backend, **renderer);

  std::unique_ptr<PngTap> tap;
  if (offscreen && !o.outDir.empty()) tap = std::make_unique<PngTap>(*offscreen, o.outDir);
  DemoObserver observer(**scene, tap.get(), o.everyNth);

  ScriptedInput script;
  const std::int64_t t0 = clock->nowUs();
  script.add(t0 + static_cast<std::int64_t>(o.startPressS * 1e6), kiosk::Button::Start);
  loop::InputPort* inputs[] = {&script};

  std::unique_ptr<store::SessionWriter> sessions;
  if (!o.stateDir.empty()) {
    auto id = profileNamed(o.stateDir, o.profile);
    if (!id) return std::unexpected(id.error());
    out.profileId = *id;
    auto w = store::SessionWriter::start(store::sessionDbPath(o.stateDir));
    if (!w) return std::unexpected(w.error());
    sessions = std::move(*w);
  }
  UnsupervisedWatchdog watchdog;

  // --audio-out: the speech thread speaks into the session's track.
  std::optional<speech::SpeechEngine> voice;
  std::unique_ptr<speech::SpeechTrack> track;
  std::unique_ptr<speech::Speaker> speaker;
  if (!o.audioOut.empty()) {
    auto engine = speech::SpeechEngine::open({});
    if (!engine) return std::unexpected(engine.error());
    voice = std::move(*engine);
    auto wav = speech::WavWriter::create(o.audioOut, voice->sampleRate());
    if (!wav) return std::unexpected(wav.error());
    track = std::make_unique<speech::SpeechTrack>(std::move(*wav));
    observer.track_ = track.get();
    speaker = speech::Speaker::start(*voice, *track, *clock, 100, nullptr);
  }

  loop::LoopSettings settings;
  settings.feedback = o.feedback;
  if (o.sessionSeconds > 0)
    settings.sessionLimitUs = static_cast<std::int64_t>(o.sessionSeconds * 1e6);
  loop::LoopPorts ports;
  ports.sources = (*scene)->sources();
  ports.screen = &screen;
  ports.inputs = inputs;
  ports.observer = &observer;
  ports.watchdog = &watchdog;
  ports.sessions = sessions.get();
  ports.profileId = out.profileId;
  ports.speech = speaker.get();
  auto created = loop::FrameLoop::create(*clock, ports, routines, settings);
  if (!created) return std::unexpected(created.error());
  loop::FrameLoop& fl = **created;
  if (auto s = fl.start(); !s) return std::unexpected(s.error());

  // A long routine gets its length and two minutes (calibration, countdown, result) at least.
  const double routineS = static_cast<double>(routines[0].frames.size()) / 30.0;
  const std::int64_t limit =
      t0 + static_cast<std::int64_t>(std::max(o.limitS, routineS + 120.0) * 1e6);
  const std::int64_t wall0 = loop::monotonicNowNs();
  bool vanished = false, returned = false;
  std::uint64_t fusedAtVanish = 0, fusedAtReturn = 0, sensorFramesAtReturn = 0;
  int presses = 1;
  for (;;) {
    fl.step();
    const std::int64_t now = clock->nowUs();
    // A calibration that did not work (the person is told why) ends in idle: press again, as the
    // person would, a few times.
    if (fl.kiosk().state() == kiosk::State::Idle && observer.sessionStartUs_ < 0 && presses < 4 &&
        now > t0 + static_cast<std::int64_t>(o.startPressS * 1e6) &&
        script.nextDueUs() == loop::kNever) {
      script.add(now + 1'000'000, kiosk::Button::Start);
      ++presses;
    }
    if (now >= limit) break;
    if (observer.resultUs_ >= 0 &&
        now >= observer.resultUs_ + static_cast<std::int64_t>(o.resultHoldS * 1e6) &&
        (!tap || observer.resultWritten_))
      break;
    if (o.vanishSensor && observer.sessionStartUs_ >= 0 && observer.resultUs_ < 0) {
      const double inSession = static_cast<double>(now - observer.sessionStartUs_) * 1e-6;
      auto& sensor = (*scene)->sensor(*o.vanishSensor);
      if (!vanished && inSession >= o.vanishFromS) {
        sensor.setPresent(false);
        vanished = true;
        fusedAtVanish = fl.counters().fused;
      }
      if (vanished && !returned && inSession >= o.vanishUntilS) {
        sensor.setPresent(true);
        returned = true;
        out.framesWhileVanished = fl.counters().fused - fusedAtVanish;
        fusedAtReturn = fl.counters().fused;
        sensorFramesAtReturn = fl.counters().framesPerSensor[*o.vanishSensor];
      }
    }
    if (fl.kiosk().state() == kiosk::State::Session) {
      const auto& ses = std::get<display::SessionScreen>(fl.currentScreen());
      if (fl.kiosk().lostDuringSession() != 0 && ses.notice.find("lost") != std::string::npos)
        out.sawLostNotice = true;
      if (ses.notice.find("back") != std::string::npos) out.sawBackNotice = true;
    }
  }
  const double wall = static_cast<double>(loop::monotonicNowNs() - wall0) * 1e-9;
  fl.stop();
  if (returned) {
    out.fusedAfterReturn = fl.counters().fused - fusedAtReturn;
    out.returnedSensorFramesAfter =
        fl.counters().framesPerSensor[*o.vanishSensor] - sensorFramesAtReturn;
  }
  if (sessions) {
    sessions->drain();
    out.stored = sessions->committed() > 0;
  }
  if (speaker) {
    speaker->finish();
    out.spokenCues.assign(speaker->history().begin(), speaker->history().end());
    out.sessionStartUs = observer.sessionStartUs_;
    out.sessionEndUs = observer.sessionEndUs_ >= 0 ? observer.sessionEndUs_ : clock->nowUs();
    if (auto f = track->finish(out.sessionEndUs); !f) return std::unexpected(f.error());
    out.trackSeconds = track->seconds();
  }
  if (tap) {
    tap->finish();  // writes what is queued
    out.pngs = tap->written();
  }

  out.completed = observer.resultUs_ >= 0 && fl.lastSession().valid;
  out.session = fl.lastSession();
  out.counters = fl.counters();
  out.timings = fl.timings();
  out.states = observer.states_;
  out.wallSeconds = wall;
  out.fps = wall > 0 ? static_cast<double>(out.counters.shown) / wall : 0;
  for (std::size_t i = 0; i < 3; ++i)
    out.worstLimbs[i] = std::string(limbName(out.session.worstLimbs[i]));

  cli::JsonWriter j;
  j.beginObject();
  j.key("exercise").value(virt::exerciseName(o.exercise));
  j.key("mistake").value(o.mistake);
  j.key("session_cost").value(static_cast<double>(out.session.sessionCost));
  j.key("worst_limbs").beginArray();
  for (const auto& w : out.worstLimbs) j.value(w);
  j.endArray();
  j.key("frames").value(static_cast<long long>(out.counters.shown));
  j.key("fps").value(out.fps);
  const Quantiles lat = quantiles(out.timings.latency, 1e-3);
  j.key("latency_ms").beginObject().key("p50").value(lat.p50).key("p99").value(lat.p99).endObject();
  j.key("stages_us").beginObject();
  for (std::size_t s = 0; s < loop::kStageCount; ++s) {
    const Quantiles q = quantiles(out.timings.stages[s], 1.0);
    j.key(loop::kStageNames[s])
        .beginObject()
        .key("p50")
        .value(q.p50)
        .key("p99")
        .value(q.p99)
        .endObject();
  }
  j.endObject();
  j.key("routine").value(out.routineSource);
  j.key("sensors").value(o.level == loop::SourceLevel::Depth
                             ? "virtual Kinect, depth through body tracking: front, left45"
                             : "virtual Kinect, skeleton level: front, left45");
  j.key("clock").value(o.fast ? "simulated" : "real time");
  j.key("screen").value(out.offscreen ? "off-screen" : out.screen);
  j.key("fused_frames").value(static_cast<long long>(out.counters.fused));
  j.key("graded_frames").value(static_cast<long long>(out.counters.graded));
  // Real time: the longest single step of the loop (the session's end included) and the longest
  // wait between two watchdog feeds (systemd restarts the kiosk past WatchdogSec).
  j.key("longest_step_ms").value(static_cast<double>(out.counters.longestStepUs) * 1e-3);
  j.key("watchdog_max_gap_ms").value(static_cast<double>(out.counters.watchdogMaxGapUs) * 1e-3);
  j.key("dtw_window").value(0LL);
  if (!o.stateDir.empty()) {
    j.key("stored").value(out.stored);
    j.key("profile_id").value(static_cast<long long>(out.profileId));
  }
  if (!o.audioOut.empty()) {
    // Times in seconds from the session's start, as on the track.
    const auto sinceStart = [&](std::int64_t us) {
      return static_cast<double>(us - out.sessionStartUs) * 1e-6;
    };
    j.key("speech").beginObject();
    j.key("audio_out").value(o.audioOut);
    j.key("track_s").value(out.trackSeconds);
    j.key("cues").beginArray();
    for (const speech::CueRecord& c : out.spokenCues) {
      j.beginObject().key("t_s").value(sinceStart(c.cue.atUs));
      j.key("text").value(std::string(c.cue.words()));
      j.key("fate").value(speech::cueFateName(c.fate));
      if (c.fate == speech::CueFate::Spoken)
        j.key("start_s").value(sinceStart(c.startUs)).key("end_s").value(sinceStart(c.endUs));
      j.endObject();
    }
    j.endArray();
    j.endObject();
  }
  j.endObject();
  out.summaryJson = j.str();
  return out;
}

}  // namespace tandem::demo
