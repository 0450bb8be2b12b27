#include "demo/demo_run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include "app/kiosk_assembly.hpp"
#include "config/config.hpp"
#include "demo/scripted_input.hpp"
#include "io/binary_file.hpp"
#include "io/json_writer.hpp"
#include "io/sha256.hpp"
#include "loop/virtual_routine.hpp"
#include "routines/library.hpp"
#include "speech/speech_track.hpp"
#include "store/session_db.hpp"
#include "store/session_writer.hpp"

namespace tandem::demo {

namespace {

// Follows the run: the states seen, the session's start and the result's, the result screen to
// result.png (the assembly starts the virtual person and writes every Nth frame). Everything it
// does per frame is fixed-size.
class DemoObserver final : public loop::LoopObserver {
 public:
  void onState(kiosk::State from, kiosk::State to, std::int64_t nowUs) noexcept override {
    (void)from;
    if (states_.size() < states_.capacity()) states_.push_back(to);
    if (to == kiosk::State::Session) {
      sessionStartUs_ = nowUs;
      if (track_) track_->setOrigin(nowUs);
    }
    if (to == kiosk::State::Scoring) sessionEndUs_ = nowUs;
    if (to == kiosk::State::Result) resultUs_ = nowUs;
  }
  void onShown(std::uint64_t frame, kiosk::State state) noexcept override {
    (void)frame;
    if (tap_ && state == kiosk::State::Result && !resultWritten_)
      resultWritten_ = tap_->capture("result.png");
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
  app::PngTap* tap_ = nullptr;
  speech::SpeechTrack* track_ = nullptr;  // --audio-out: its time zero is the session's start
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
  auto r = decodeRoutine(*bytes, io::sha256Hex);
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

double ms(std::int64_t us) {
  return static_cast<double>(us) * 1e-3;
}

struct Quantiles {
  double p50, p99;
};
Quantiles quantiles(const loop::Histogram& h, double scale) {
  return {h.quantile(0.5) * scale, h.quantile(0.99) * scale};
}

// The shipped routine of the exercise (installed, or this source tree's when run from a build
// folder); failing both, the same made here by the virtual Kinect's canonical expert.
Result<std::vector<Routine>> demoRoutines(const DemoOptions& o, std::string& source) {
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
    source = o.routineFile;
    folders.clear();
  }
  for (const auto& dir : folders) {
    const routines::Library lib = routines::loadLibrary({dir});
    if (const auto* e = lib.find(virt::exerciseName(o.exercise))) {
      routines.push_back(e->routine);
      source = e->path.string();
      break;
    }
  }
  if (routines.empty()) {
    auto routine = loop::virtualRoutine(o.exercise);
    if (!routine) return std::unexpected(routine.error());
    routines.push_back(std::move(*routine));
    source = "made now by the virtual Kinect";
  }

  return routines;
}

std::string summaryJson(const DemoOptions& o, const DemoOutcome& out, const loop::CueStage& cues) {
  io::JsonWriter j;
  j.beginObject();
  j.key("exercise").value(virt::exerciseName(o.exercise));
  j.key("mistake").value(o.mistake);
  j.key("session_cost").value(static_cast<double>(out.session.sessionCost));
  // The coaching (SPEC §7.2): the score, and every cue given, from the session's start.
  j.key("score").value(static_cast<long long>(out.session.score));
  j.key("still_cost").value(static_cast<double>(cues.stillCost()));
  j.key("cost_above_floor").value(static_cast<double>(cues.costAboveFloor()));
  j.key("ranking_costs").beginObject();
  for (std::size_t i = 1; i < kJointCount; ++i)
    j.key(std::string(jointName(i))).value(static_cast<double>(cues.rankingCosts()[i]));
  j.endObject();
  j.key("score_word").value(std::string(coaching::scoreWord(out.session.score)));
  j.key("advice").value(std::string(cues.advice().text()));
  j.key("cues").beginArray();
  for (const coaching::Cue& c : cues.given()) {
    j.beginObject();
    j.key("t_s").value(static_cast<double>(c.timeUs - cues.sessionStartUs()) * 1e-6);
    j.key("text").value(std::string(c.text()));
    j.key("limb").value(c.limb < kLimbCount ? std::string(limbName(c.limb)) : std::string());
    j.endObject();
  }
  j.endArray();
  j.key("worst_limbs").beginArray();
  for (const auto& w : out.worstLimbs) j.value(w);
  j.endArray();
  // The repetitions and the worked angles' ranges, as `tandem score --json` has them.
  const store::SessionReps& reps = out.session.reps;
  j.key("reps").value(static_cast<long long>(reps.counted));
  j.key("reps_target").value(static_cast<long long>(reps.target));
  j.key("rom").beginObject();
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    if (!reps.known() || !reps.worked(a)) continue;
    j.key(motionAngleName(a)).beginObject();
    j.key("reached").value(static_cast<double>(reps.reached[a]));
    j.key("target").value(static_cast<double>(reps.rangeTarget[a])).endObject();
  }
  j.endObject();
  j.key("worst_scores").beginArray();  // their final scores Z, worst first
  for (const float z : out.session.worstScores) j.value(static_cast<double>(z));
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
  j.key("sensors").value(o.level == SourceLevel::Depth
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
  // Where that longest step went: the screen's draw (the demo's PNG read-back, its observer,
  // included) and the state it was in.
  j.key("longest_step_draw_ms").value(static_cast<double>(out.counters.longestStepDrawUs) * 1e-3);
  j.key("longest_step_observer_ms")
      .value(static_cast<double>(out.counters.longestStepObserverUs) * 1e-3);
  j.key("longest_step_state").value(kiosk::stateName(out.counters.longestStepState));
  // What the machine took and what the code cost: the longest step's processor time and its time
  // off the processor (ready in the run queue when it blocked on nothing: longest_step_blocks 0),
  // and the step that cost the most processor time (loop/step_meter.hpp).
  j.key("longest_step_cpu_ms").value(ms(out.counters.longestStepCpuUs));
  j.key("longest_step_off_cpu_ms").value(ms(out.counters.longestStepOffCpuUs));
  j.key("longest_step_blocks").value(static_cast<long long>(out.counters.longestStepBlocks));
  j.key("costliest_step_cpu_ms").value(ms(out.counters.costliestStepCpuUs));
  j.key("costliest_step_ms").value(ms(out.counters.costliestStepWallUs));
  j.key("costliest_step_state").value(kiosk::stateName(out.counters.costliestStepState));
  j.key("blocking_steps").value(static_cast<long long>(out.counters.blockingSteps));
  const Quantiles cpu = quantiles(out.timings.stepCpu, 1.0);
  j.key("step_cpu_us").beginObject().key("p50").value(cpu.p50).key("p99").value(cpu.p99).endObject();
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
  return j.str();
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
  auto routines = demoRoutines(o, out.routineSource);
  if (!routines) return std::unexpected(routines.error());

  std::unique_ptr<store::SessionWriter> sessions;
  if (!o.stateDir.empty()) {
    auto id = profileNamed(o.stateDir, o.profile);
    if (!id) return std::unexpected(id.error());
    out.profileId = *id;
    auto w = store::SessionWriter::start(store::sessionDbPath(o.stateDir));
    if (!w) return std::unexpected(w.error());
    sessions = std::move(*w);
  }

  // The kiosk as `tandem kiosk` assembles it, on two virtual Kinects, the attached screen when
  // there is one (else off-screen), and a script for its button.
  DemoObserver observer;
  ScriptedInput script;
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

  app::KioskPlan plan;
  config::SensorConfig front, left;
  front.kind = left.kind = config::SensorKind::Virtual;
  front.placement = "front";
  left.placement = "left45";
  plan.sensors = {front, left};
  plan.scene.exercise = o.exercise;
  plan.scene.mistake = o.mistake;
  plan.scene.person = o.person;
  plan.scene.intrinsics = o.sensorIntrinsics;
  plan.scene.level = o.level;
  plan.display.where = o.offscreenOnly ? app::DisplayPlan::Where::Offscreen
                                       : app::DisplayPlan::Where::AttachedElseOffscreen;
  plan.display.offscreenSize = o.size;
  plan.display.pngDir = o.outDir;
  plan.everyNth = o.everyNth;
  plan.inputs = {&script};
  plan.settings.feedback = o.feedback;
  if (o.sessionSeconds > 0)
    plan.settings.sessionLimitUs = static_cast<std::int64_t>(o.sessionSeconds * 1e6);
  plan.observer = &observer;
  plan.watchdog = &watchdog;
  plan.sessions = sessions.get();
  plan.speech = speaker.get();
  plan.profileId = out.profileId;
  const app::Report report = [log](service::LogLevel, const std::string& m) {
    if (log) std::fprintf(log, "%s\n", m.c_str());
  };
  auto kiosk = app::Kiosk::assemble(*clock, *routines, std::move(plan), report);
  if (!kiosk) return std::unexpected(kiosk.error());
  sources::Scene& scene = *(*kiosk)->sensors().scene;
  app::PngTap* tap = (*kiosk)->display().tap();
  observer.tap_ = tap;
  out.offscreen = (*kiosk)->display().offscreen() != nullptr;
  out.screen = (*kiosk)->display().description();

  const std::int64_t t0 = clock->nowUs();
  script.add(t0 + static_cast<std::int64_t>(o.startPressS * 1e6), kiosk::Button::Start);
  loop::FrameLoop& fl = (*kiosk)->loop();
  if (auto s = fl.start(); !s) return std::unexpected(s.error());

  // A long routine gets its length and two minutes (calibration, countdown, result) at least.
  const double routineS = static_cast<double>((*routines)[0].frames.size()) / 30.0;
  const std::int64_t limit =
      t0 + static_cast<std::int64_t>(std::max(o.limitS, routineS + 120.0) * 1e6);
  const std::int64_t wall0 = monotonicNowNs();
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
        script.nextDueUs() == kNever) {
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
      auto& sensor = scene.sensor(*o.vanishSensor);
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
    // The screen last filled: while the render thread is busy the kiosk may already be in its
    // session while the screen is still the countdown's.
    const auto* ses = std::get_if<display::SessionScreen>(&fl.currentScreen());
    if (ses && fl.kiosk().state() == kiosk::State::Session) {
      if (fl.kiosk().lostDuringSession() != 0 && ses->notice.find("lost") != std::string::npos)
        out.sawLostNotice = true;
      if (ses->notice.find("back") != std::string::npos) out.sawBackNotice = true;
    }
  }
  const double wall = static_cast<double>(monotonicNowNs() - wall0) * 1e-9;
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

  out.rankingCosts = fl.cues().rankingCosts();
  const auto byFrame = fl.cues().liveCostsByExpertFrame();
  out.liveCostsByExpertFrame.assign(byFrame.begin(), byFrame.end());
  out.summaryJson = summaryJson(o, out, fl.cues());
  return out;
}

}  // namespace tandem::demo
