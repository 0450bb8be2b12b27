#include "loop/kiosk_screens.hpp"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "store/progress_screen.hpp"

namespace tandem::loop {

namespace {

constexpr std::size_t kTextRoom = 200;
constexpr std::size_t kWorstShown = 3;
constexpr std::size_t kMessageLines = 2;
// A limb is pointed out (during the session, and on the result) only when it is this bad:
// past the midpoint between the green (0.5) and yellow (0.25) stops of the colour scale (SPEC §7),
// where its colour itself says "off". A correct performer is then told nothing wrong.
constexpr float kPointOutBelow = 0.375f;

enum ScreenIndex : std::size_t { kIdle, kCalibration, kCountdown, kSession, kResult, kMessage };

void put(std::string& s, const char* fmt, ...) noexcept __attribute__((format(printf, 2, 3)));
void put(std::string& s, const char* fmt, ...) noexcept {
  char buf[kTextRoom + 1];
  va_list ap;
  va_start(ap, fmt);
  const int n = std::vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  const std::size_t len =
      n < 0 ? 0 : std::min({static_cast<std::size_t>(n), kTextRoom, s.capacity()});
  s.assign(buf, len);
}

void putView(std::string& s, std::string_view v) noexcept {
  s.assign(v.data(), std::min(v.size(), s.capacity()));
}

// Skeleton space (x to the sensor's left) to the screen's x right, y up.
void turnForScreen(const Skeleton& in, Skeleton& out) noexcept {
  out = in;
  for (auto& p : out.position) p.x() = -p.x();
}

template <class T>
T& as(display::Screen& s) noexcept {
  return *std::get_if<T>(&s);
}

}  // namespace

void KioskScreens::reserve() {
  using namespace display;
  IdleScreen idle;
  for (const Routine& r : loop_.routines) {
    RoutineEntry e;
    e.name = r.name;
    const double seconds = static_cast<double>(r.frames.size()) *
                           static_cast<double>(loop_.settings.framePeriodUs) * 1e-6;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%d:%02d · %zu step%s", static_cast<int>(seconds) / 60,
                  static_cast<int>(std::lround(seconds)) % 60, r.steps.size(),
                  r.steps.size() == 1 ? "" : "s");
    e.detail = buf;
    idle.routines.push_back(std::move(e));
  }
  idle.userName.reserve(kTextRoom);
  // Room for a full roster: the names shown now in the list, the others kept aside.
  idle.profiles.reserve(store::kRosterMax);
  spareProfileNames_.reserve(store::kRosterMax);
  for (std::size_t i = 0; i < store::kRosterMax; ++i) {
    spareProfileNames_.emplace_back();
    spareProfileNames_.back().reserve(store::kProfileNameMax);
  }
  screens_[kIdle] = std::move(idle);

  CalibrationScreen cal;
  cal.instruction.reserve(kTextRoom);
  cal.reason.reserve(kTextRoom);
  cal.sensors.resize(loop_.sensors);
  for (std::size_t s = 0; s < loop_.sensors; ++s) {
    cal.sensors[s].name =
        "Sensor " + std::to_string(s + 1) + " (" + loop_.ports.sources[s]->info().bus + ")";
  }
  screens_[kCalibration] = std::move(cal);

  CountdownScreen cd;
  cd.routineName.reserve(kTextRoom);
  cd.hint.reserve(kTextRoom);
  screens_[kCountdown] = std::move(cd);

  SessionScreen ses;
  ses.routineName.reserve(kTextRoom);
  ses.stepCaption.reserve(kTextRoom);
  ses.cue.reserve(kTextRoom);
  ses.notice.reserve(kTextRoom);
  screens_[kSession] = std::move(ses);

  ResultScreen res;
  res.routineName.reserve(kTextRoom);
  res.scoreWord.reserve(kTextRoom);
  res.advice.reserve(kTextRoom);
  res.worstLimbs.resize(kWorstShown);
  for (auto& w : res.worstLimbs) w.reserve(kTextRoom);
  res.costHistory.reserve(in_.sessions.costHistory().capacity());
  spareLimbNames_.reserve(kWorstShown);
  screens_[kResult] = std::move(res);

  MessageScreen msg;
  msg.title.reserve(kTextRoom);
  msg.lines.resize(kMessageLines);
  for (auto& l : msg.lines) l.reserve(kTextRoom);
  screens_[kMessage] = std::move(msg);
}

const display::Screen& KioskScreens::fill(std::int64_t nowUs) noexcept {
  switch (loop_.kiosk.state()) {
    case kiosk::State::Idle:
      fillIdle();
      current_ = kIdle;
      break;
    case kiosk::State::Calibrating:
      fillCalibration(nowUs);
      current_ = kCalibration;
      break;
    case kiosk::State::Countdown:
      fillCountdown(nowUs);
      current_ = kCountdown;
      break;
    case kiosk::State::Session:
      fillSession(nowUs);
      current_ = kSession;
      break;
    case kiosk::State::Scoring:
      fillScoring();
      current_ = kMessage;
      break;
    case kiosk::State::Result:
      fillResult();
      current_ = kResult;
      break;
    case kiosk::State::Message:
      fillMessage();
      current_ = kMessage;
      break;
    case kiosk::State::Technician:
      fillTechnician(nowUs);
      break;
  }
  return screens_[current_];
}

void KioskScreens::fillIdle() noexcept {
  auto& s = as<display::IdleScreen>(screens_[kIdle]);
  s.selected = loop_.session.selected;
  s.calibrated = loop_.kiosk.calibrated();
  // The profiles (SPEC §10): the list while asking "who are you?", the name on the routine step.
  const std::size_t n = in_.sessions.roster().count;
  while (s.profiles.size() > n) {
    spareProfileNames_.push_back(std::move(s.profiles.back()));
    s.profiles.pop_back();
  }
  while (s.profiles.size() < n && !spareProfileNames_.empty()) {
    s.profiles.push_back(std::move(spareProfileNames_.back()));
    spareProfileNames_.pop_back();
  }
  for (std::size_t i = 0; i < s.profiles.size(); ++i)
    putView(s.profiles[i], in_.sessions.roster().profiles[i].view());
  s.profile = n > 0 ? std::min(loop_.kiosk.profile(), n - 1) : 0;
  s.askProfile = loop_.kiosk.state() == kiosk::State::Idle &&
                 loop_.kiosk.idleStep() == kiosk::IdleStep::Profile && n > 1;
  if (n > 1)
    putView(s.userName, in_.sessions.roster().profiles[s.profile].view());
  else
    s.userName.clear();
}

void KioskScreens::fillCalibration(std::int64_t) noexcept {
  using display::CalibrationPhase;
  auto& s = as<display::CalibrationScreen>(screens_[kCalibration]);
  for (std::size_t k = 0; k < loop_.sensors; ++k) {
    s.sensors[k].connected = (loop_.kiosk.present() & (1u << k)) != 0;
    turnForScreen(in_.sensors.lastSeen(k), s.sensors[k].skeleton);
  }
  s.progress = std::min(
      1.0f, static_cast<float>(in_.calibration.framesCollected()) /
                static_cast<float>(std::max<std::size_t>(loop_.settings.calibrationFrames, 1)));
  switch (loop_.kiosk.calibrationStep()) {
    case kiosk::CalibrationStep::Collecting:
      s.phase = CalibrationPhase::Collecting;
      put(s.instruction, "Stand still, facing sensor 1, arms at your sides");
      break;
    case kiosk::CalibrationStep::Solving:
      s.phase = CalibrationPhase::Collecting;
      put(s.instruction, "One moment...");
      break;
    case kiosk::CalibrationStep::Succeeded:
      s.phase = CalibrationPhase::Succeeded;
      s.residualMm = in_.calibration.residualMm();
      put(s.instruction, "Calibrated");
      break;
    case kiosk::CalibrationStep::Failed: {
      s.phase = CalibrationPhase::Failed;
      put(s.instruction, "Calibration did not work");
      switch (loop_.kiosk.failure()) {
        case kiosk::FailureReason::Refused:
          put(s.reason, "%s. Stand in view of every sensor and try again.",
              in_.calibration.refusal().c_str());
          break;
        case kiosk::FailureReason::NotSeen: {
          std::size_t worst = 0;
          for (std::size_t k = 1; k < loop_.sensors; ++k)
            if (in_.calibration.seenFrames()[k] < in_.calibration.seenFrames()[worst]) worst = k;
          put(s.reason, "Sensor %zu (%s) does not see you. Step into its view and try again.",
              worst + 1, loop_.ports.sources[worst]->info().bus.c_str());
          break;
        }
        case kiosk::FailureReason::SensorLost:
          put(s.reason, "Sensor %zu (%s) was disconnected.", loop_.kiosk.failedSensor() + 1,
              loop_.ports.sources[loop_.kiosk.failedSensor()]->info().bus.c_str());
          break;
        case kiosk::FailureReason::SensorMissing:
        case kiosk::FailureReason::None:
          put(s.reason, "A sensor is missing.");
          break;
      }
      break;
    }
  }
}

void KioskScreens::fillCountdown(std::int64_t nowUs) noexcept {
  auto& s = as<display::CountdownScreen>(screens_[kCountdown]);
  s.secondsLeft = loop_.kiosk.countdownSecondsLeft(nowUs);
  putView(s.routineName, loop_.routines[loop_.session.selected].name);
  put(s.hint, "Get ready to do as the expert does");
}

void KioskScreens::aimViewAt(const Routine& r, std::size_t step, std::int64_t nowUs) noexcept {
  std::size_t first = 0, last = r.frames.size() - 1;
  if (step < r.steps.size()) {
    first = r.steps[step].firstFrame;
    last = r.steps[step].lastFrame;
  }
  if (first > last || last >= r.frames.size()) return;
  const auto frames = std::span(r.frames).subspan(first, last - first + 1);
  if (const auto yaw = display::viewYawForMotion(frames)) viewYaw_.aim(*yaw, nowUs);
}

void KioskScreens::fillSession(std::int64_t nowUs) noexcept {
  auto& s = as<display::SessionScreen>(screens_[kSession]);
  const Routine& r = loop_.routines[loop_.session.selected];
  const std::int64_t elapsed = loop_.kiosk.sessionElapsedUs(nowUs);
  const std::size_t k = std::min<std::size_t>(
      r.frames.size() - 1,
      static_cast<std::size_t>(std::max<std::int64_t>(0, elapsed) / loop_.settings.framePeriodUs));
  s.user = in_.voting.userInBodyFrame();
  s.expert = r.frames[k];  // the expert plays the routine in time: a ghost to follow
  s.showExpert = true;
  putView(s.routineName, r.name);
  const RoutineStep* step = nullptr;
  for (const RoutineStep& st : r.steps)
    if (k >= st.firstFrame && k <= st.lastFrame) step = &st;
  if (loop_.session.startUs != viewSessionUs_) {  // each session starts from the default angle
    viewYaw_ = display::ViewYawEase{};
    viewStep_ = kNoViewStep;
    viewSessionUs_ = loop_.session.startUs;
  }
  const std::size_t viewFor = r.steps.empty() ? 0
                              : step != nullptr ? static_cast<std::size_t>(step - r.steps.data())
                                                : kNoViewStep;
  if (viewFor != viewStep_ && viewFor != kNoViewStep) aimViewAt(r, viewFor, nowUs);
  viewStep_ = viewFor;
  s.viewYawDeg = viewYaw_.at(nowUs);
  if (step)
    putView(s.stepCaption, step->caption);
  else
    put(s.stepCaption, "%s",
        elapsed >= static_cast<std::int64_t>(r.frames.size()) * loop_.settings.framePeriodUs
            ? "Well done: relax"
            : "Follow the expert");
  s.progress = std::clamp(
      static_cast<float>(elapsed) / static_cast<float>(static_cast<std::int64_t>(r.frames.size()) *
                                                       loop_.settings.framePeriodUs),
      0.0f, 1.0f);
  s.cue.clear();
  s.praise = false;
  if (loop_.kiosk.sessionFeedback()) {
    in_.grading.grader().liveScores(s.limbScores);
    // The coach's cue of the moment (loop/cue_stage.hpp), the same words the speech says.
    putView(s.cue, in_.cues.current().text());
    s.praise = in_.cues.current().kind == coaching::CueKind::Praise;
  } else {
    s.limbScores.fill(display::kUngraded);  // the paper's control condition: no colours
  }
  std::size_t back = 0;
  const std::uint32_t lost = loop_.kiosk.lostDuringSession();
  if (loop_.pausedForAbsence(nowUs)) {
    put(s.notice, "Paused: nobody in view. Step in front of the sensors to go on");
  } else if (lost != 0) {
    std::size_t gone = 0;
    while (gone < loop_.sensors && !(lost & (1u << gone))) ++gone;
    std::size_t still = 0;
    while (still < loop_.sensors && !(loop_.kiosk.present() & (1u << still))) ++still;
    put(s.notice, "Sensor %zu lost: going on with sensor %zu", gone + 1, still + 1);
  } else if (loop_.kiosk.backNotice(nowUs, back)) {
    put(s.notice, "Sensor %zu is back", back + 1);
  } else if (loop_.ports.speech && loop_.kiosk.speechMutedRecently(nowUs)) {
    put(s.notice, "Spoken cues off for this session");
  } else {
    s.notice.clear();
  }
}

void KioskScreens::fillResult() noexcept {
  auto& s = as<display::ResultScreen>(screens_[kResult]);
  putView(s.routineName, loop_.routines[loop_.session.selected].name);
  s.sessionCost = loop_.session.outcome.sessionCost;
  s.score = loop_.session.outcome.score;
  putView(s.scoreWord, coaching::scoreWord(loop_.session.outcome.score));
  putView(s.advice, in_.cues.advice().text());
  s.stepsDone = std::min(in_.cues.stepsDone(), in_.cues.steps());
  s.steps = in_.cues.steps();
  // Only the limbs that were off are named. The strings move between the list and a spare
  // list (their buffers with them), so that neither shrinking nor growing allocates.
  std::size_t bad = 0;
  while (bad < loop_.session.outcome.worstLimbs.size() &&
         loop_.session.outcome.worstScores[bad] < kPointOutBelow)
    ++bad;
  while (s.worstLimbs.size() > bad) {
    spareLimbNames_.push_back(std::move(s.worstLimbs.back()));
    s.worstLimbs.pop_back();
  }
  while (s.worstLimbs.size() < bad && !spareLimbNames_.empty()) {
    s.worstLimbs.push_back(std::move(spareLimbNames_.back()));
    spareLimbNames_.pop_back();
  }
  for (std::size_t i = 0; i < s.worstLimbs.size(); ++i)
    putView(s.worstLimbs[i], limbName(loop_.session.outcome.worstLimbs[i]));
  // The stored history's trend (SPEC §8) once the writer has committed this session; until then,
  // and without a database, this run's own sessions.
  if (const store::ProgressSnapshot* trend = in_.sessions.storedTrend(loop_)) {
    store::showProgress(*trend, s);
    return;
  }
  s.costHistory.assign(in_.sessions.costHistory().begin(), in_.sessions.costHistory().end());
  s.verdict = display::TrendVerdict::NotEnoughData;
}

void KioskScreens::fillMessage() noexcept {
  using display::MessageKind;
  auto& s = as<display::MessageScreen>(screens_[kMessage]);
  const std::size_t k = loop_.kiosk.messageSensor();
  const char* where = k < loop_.sensors ? loop_.ports.sources[k]->info().bus.c_str() : "";
  switch (loop_.kiosk.messageTopic()) {
    case kiosk::MessageTopic::SensorMissing:
      s.kind = MessageKind::Warning;
      put(s.title, "Sensor %zu is not connected", k + 1);
      put(s.lines[0], "Check the cable of sensor %zu (%s).", k + 1, where);
      put(s.lines[1], "The box goes on with the other sensors.");
      break;
    case kiosk::MessageTopic::SensorBack:
      s.kind = MessageKind::Success;
      put(s.title, "Sensor %zu is back", k + 1);
      put(s.lines[0], "Sensor %zu (%s) works again.", k + 1, where);
      s.lines[1].clear();
      break;
    case kiosk::MessageTopic::NoSensor:
      s.kind = MessageKind::Error;
      put(s.title, "No sensor connected");
      put(s.lines[0], "Connect the sensors, then press start.");
      s.lines[1].clear();
      break;
    case kiosk::MessageTopic::ButtonsLost:
      s.kind = MessageKind::Error;
      put(s.title, "A button was unplugged");
      put(s.lines[0], "Plug the button back in; it works again at once.");
      put(s.lines[1], "Until then nothing can be started from it.");
      break;
    case kiosk::MessageTopic::ButtonsBack:
      s.kind = MessageKind::Success;
      put(s.title, "The button is back");
      put(s.lines[0], "Press start to begin.");
      s.lines[1].clear();
      break;
    case kiosk::MessageTopic::Recalibrate:
      s.kind = MessageKind::Error;
      put(s.title, "Sensor %zu was moved or replaced", k + 1);
      put(s.lines[0], "Sensor %zu (%s) no longer matches the calibration.", k + 1, where);
      put(s.lines[1], "Press start: the box calibrates again first.");
      break;
    case kiosk::MessageTopic::NobodyInView:
      s.kind = MessageKind::Info;
      put(s.title, "Nobody in view");
      put(s.lines[0], "The session was stopped and not kept.");
      put(s.lines[1], "Press start to begin again.");
      break;
    case kiosk::MessageTopic::StickExport:
      fillExportMessage(s);
      break;
    case kiosk::MessageTopic::Error:
      s.kind = MessageKind::Error;
      put(s.title, "Something went wrong");
      put(s.lines[0], "Press start to go on.");
      s.lines[1].clear();
      break;
  }
}

// What the stick's export did (store/export_status.hpp): counts and whether sealed, never names.
void KioskScreens::fillExportMessage(display::MessageScreen& s) noexcept {
  using display::MessageKind;
  const store::ExportNotice& e = in_.exports.notice();
  const char* reports = e.reports == 1 ? "report" : "reports";
  const char* sessions = e.sessions == 1 ? "session" : "sessions";
  switch (e.outcome) {
    case store::ExportOutcome::Sealed:
      s.kind = MessageKind::Success;
      put(s.title, "Exported to the stick");
      put(s.lines[0], "%zu %s (%zu %s), sealed: only the clinic can open them.", e.reports,
          reports, e.sessions, sessions);
      put(s.lines[1], "The stick may be removed.");
      break;
    case store::ExportOutcome::Plaintext:
      s.kind = MessageKind::Warning;
      put(s.title, "Exported to the stick");
      put(s.lines[0], "%zu %s (%zu %s), not sealed: anyone with the stick can read them.",
          e.reports, reports, e.sessions, sessions);
      put(s.lines[1], "The stick may be removed.");
      break;
    case store::ExportOutcome::Refused:
      s.kind = MessageKind::Error;
      put(s.title, "Nothing exported to the stick");
      put(s.lines[0], "Refused: %.*s.", static_cast<int>(e.reasonView().size()),
          e.reasonView().data());
      put(s.lines[1], "Reports leave the box only sealed to the clinic's key.");
      break;
    case store::ExportOutcome::Failed:
      s.kind = MessageKind::Error;
      put(s.title, "The export to the stick failed");
      put(s.lines[0], "%.*s", static_cast<int>(e.reasonView().size()), e.reasonView().data());
      put(s.lines[1], "Plug the stick in again, or ask the technician.");
      break;
  }
}

// While the session is closed off the loop (a moment; seconds for a long routine on a slow box).
void KioskScreens::fillScoring() noexcept {
  auto& s = as<display::MessageScreen>(screens_[kMessage]);
  s.kind = display::MessageKind::Info;
  put(s.title, "Scoring your session...");
  put(s.lines[0], "%zu frames graded. The result follows in a moment.",
      loop_.session.outcome.frames);
  s.lines[1].clear();
}

// Technician mode (SPEC §9): what to press, the take as it is recorded, and where it went.
void KioskScreens::fillTechnician(std::int64_t nowUs) noexcept {
  using display::MessageKind;
  using kiosk::RecordStep;
  const RecordStep step = loop_.kiosk.recordStep();
  if (step == RecordStep::Countdown) {
    auto& c = as<display::CountdownScreen>(screens_[kCountdown]);
    const std::int64_t left =
        loop_.settings.timings.countdownUs - (nowUs - loop_.kiosk.enteredUs());
    c.secondsLeft = static_cast<int>(std::max<std::int64_t>(0, (left + 999'999) / 1'000'000));
    put(c.routineName, "Recording an expert");
    put(c.hint, "Expert: stand still in the start pose for the first second");
    current_ = kCountdown;
    return;
  }
  if (step == RecordStep::Recording) {
    auto& s = as<display::SessionScreen>(screens_[kSession]);
    const std::int64_t elapsed = loop_.kiosk.recordingElapsedUs(nowUs);
    s.user = in_.voting.userInBodyFrame();
    s.showExpert = false;
    s.viewYawDeg = display::kThreeQuarterYawDeg;
    s.limbScores.fill(display::kUngraded);
    put(s.routineName, "Recording");
    put(s.stepCaption, "Step %zu. NEXT: a new step begins. START: stop",
        loop_.kiosk.stepsMarked() + 1);
    const auto room = static_cast<float>(std::max<std::size_t>(loop_.settings.recordMaxFrames, 1));
    s.progress = std::clamp(static_cast<float>(in_.recording.framesRecorded()) / room, 0.0f, 1.0f);
    s.cue.clear();
    put(s.notice, "%lld s recorded", static_cast<long long>(elapsed / 1'000'000));
    current_ = kSession;
    return;
  }
  auto& m = as<display::MessageScreen>(screens_[kMessage]);
  current_ = kMessage;
  switch (step) {
    case RecordStep::Ready:
      m.kind = MessageKind::Info;
      put(m.title, "Technician: record an expert");
      put(m.lines[0], "START: record after a countdown. NEXT: a step. START again: stop.");
      put(m.lines[1], "NEXT now: leave. Saved into %s", loop_.settings.recordFolder.c_str());
      break;
    case RecordStep::Saving:
      m.kind = MessageKind::Info;
      put(m.title, "Saving the recording...");
      put(m.lines[0], "%zu frames", in_.recording.framesRecorded());
      m.lines[1].clear();
      break;
    case RecordStep::Saved:
      m.kind = MessageKind::Success;
      put(m.title, "Saved: %s", in_.recording.lastTake().name.data());
      put(m.lines[0], "%.1f s, %zu step%s, in %s", in_.recording.lastTake().seconds,
          in_.recording.lastTake().steps, in_.recording.lastTake().steps == 1 ? "" : "s",
          in_.recording.lastTake().where.data());
      put(m.lines[1], "%s", "Listed after the next restart. Trusted on this box only.");
      break;
    case RecordStep::Failed:
      m.kind = MessageKind::Error;
      put(m.title, "The recording was not saved");
      put(m.lines[0], "%s", in_.recording.lastTake().where.data());
      put(m.lines[1], "Press a button to go back.");
      break;
    case RecordStep::Countdown:
    case RecordStep::Recording:
      break;
  }
}

}  // namespace tandem::loop
