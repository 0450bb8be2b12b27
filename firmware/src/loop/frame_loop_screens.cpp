// The kiosk's screens filled from the loop's state (SPEC §10). Every string and vector of the six
// screens is given its room in reserveScreens(); filling assigns within it (text longer than the
// room is cut), so a frame allocates nothing.

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "loop/frame_loop.hpp"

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

void FrameLoop::reserveScreens() {
  using namespace display;
  IdleScreen idle;
  for (const Routine& r : routines_) {
    RoutineEntry e;
    e.name = r.name;
    const double seconds =
        static_cast<double>(r.frames.size()) * static_cast<double>(settings_.framePeriodUs) * 1e-6;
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
  cal.sensors.resize(sensors_);
  for (std::size_t s = 0; s < sensors_; ++s) {
    cal.sensors[s].name =
        "Sensor " + std::to_string(s + 1) + " (" + ports_.sources[s]->info().bus + ")";
  }
  screens_[kCalibration] = std::move(cal);

  CountdownScreen cd;
  cd.routineName.reserve(kTextRoom);
  cd.hint.reserve(kTextRoom);
  screens_[kCountdown] = std::move(cd);

  SessionScreen ses;
  ses.routineName.reserve(kTextRoom);
  ses.stepCaption.reserve(kTextRoom);
  ses.worstLimb.reserve(kTextRoom);
  ses.notice.reserve(kTextRoom);
  screens_[kSession] = std::move(ses);

  ResultScreen res;
  res.routineName.reserve(kTextRoom);
  res.worstLimbs.resize(kWorstShown);
  for (auto& w : res.worstLimbs) w.reserve(kTextRoom);
  res.costHistory.reserve(costHistory_.capacity());
  spareLimbNames_.reserve(kWorstShown);
  screens_[kResult] = std::move(res);

  MessageScreen msg;
  msg.title.reserve(kTextRoom);
  msg.lines.resize(kMessageLines);
  for (auto& l : msg.lines) l.reserve(kTextRoom);
  screens_[kMessage] = std::move(msg);
}

const display::Screen& FrameLoop::fillScreen(std::int64_t nowUs) noexcept {
  switch (kiosk_.state()) {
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

void FrameLoop::fillIdle() noexcept {
  auto& s = as<display::IdleScreen>(screens_[kIdle]);
  s.selected = selected_;
  s.calibrated = kiosk_.calibrated();
  // The profiles (SPEC §10): the list while asking "who are you?", the name on the routine step.
  const std::size_t n = roster_.count;
  while (s.profiles.size() > n) {
    spareProfileNames_.push_back(std::move(s.profiles.back()));
    s.profiles.pop_back();
  }
  while (s.profiles.size() < n && !spareProfileNames_.empty()) {
    s.profiles.push_back(std::move(spareProfileNames_.back()));
    spareProfileNames_.pop_back();
  }
  for (std::size_t i = 0; i < s.profiles.size(); ++i)
    putView(s.profiles[i], roster_.profiles[i].view());
  s.profile = n > 0 ? std::min(kiosk_.profile(), n - 1) : 0;
  s.askProfile = kiosk_.state() == kiosk::State::Idle &&
                 kiosk_.idleStep() == kiosk::IdleStep::Profile && n > 1;
  if (n > 1)
    putView(s.userName, roster_.profiles[s.profile].view());
  else
    s.userName.clear();
}

void FrameLoop::fillCalibration(std::int64_t) noexcept {
  using display::CalibrationPhase;
  auto& s = as<display::CalibrationScreen>(screens_[kCalibration]);
  for (std::size_t k = 0; k < sensors_; ++k) {
    s.sensors[k].connected = (kiosk_.present() & (1u << k)) != 0;
    turnForScreen(lastSeen_[k], s.sensors[k].skeleton);
  }
  s.progress =
      std::min(1.0f, static_cast<float>(calibrator_->frames()) /
                         static_cast<float>(std::max<std::size_t>(settings_.calibrationFrames, 1)));
  switch (kiosk_.calibrationStep()) {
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
      s.residualMm = lastResidualMm_;
      put(s.instruction, "Calibrated");
      break;
    case kiosk::CalibrationStep::Failed: {
      s.phase = CalibrationPhase::Failed;
      put(s.instruction, "Calibration did not work");
      switch (kiosk_.failure()) {
        case kiosk::FailureReason::Refused:
          put(s.reason, "%s. Stand in view of every sensor and try again.",
              calibrationReason_.c_str());
          break;
        case kiosk::FailureReason::NotSeen: {
          std::size_t worst = 0;
          for (std::size_t k = 1; k < sensors_; ++k)
            if (seenFrames_[k] < seenFrames_[worst]) worst = k;
          put(s.reason, "Sensor %zu (%s) does not see you. Step into its view and try again.",
              worst + 1, ports_.sources[worst]->info().bus.c_str());
          break;
        }
        case kiosk::FailureReason::SensorLost:
          put(s.reason, "Sensor %zu (%s) was disconnected.", kiosk_.failedSensor() + 1,
              ports_.sources[kiosk_.failedSensor()]->info().bus.c_str());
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

void FrameLoop::fillCountdown(std::int64_t nowUs) noexcept {
  auto& s = as<display::CountdownScreen>(screens_[kCountdown]);
  s.secondsLeft = kiosk_.countdownSecondsLeft(nowUs);
  putView(s.routineName, routines_[selected_].name);
  put(s.hint, "Get ready to do as the expert does");
}

void FrameLoop::aimViewAt(const Routine& r, std::size_t step, std::int64_t nowUs) noexcept {
  std::size_t first = 0, last = r.frames.size() - 1;
  if (step < r.steps.size()) {
    first = r.steps[step].firstFrame;
    last = r.steps[step].lastFrame;
  }
  if (first > last || last >= r.frames.size()) return;
  const auto frames = std::span(r.frames).subspan(first, last - first + 1);
  if (const auto yaw = display::viewYawForMotion(frames)) viewYaw_.aim(*yaw, nowUs);
}

void FrameLoop::fillSession(std::int64_t nowUs) noexcept {
  auto& s = as<display::SessionScreen>(screens_[kSession]);
  const Routine& r = routines_[selected_];
  const std::int64_t elapsed = kiosk_.sessionElapsedUs(nowUs);
  const std::size_t k = std::min<std::size_t>(
      r.frames.size() - 1,
      static_cast<std::size_t>(std::max<std::int64_t>(0, elapsed) / settings_.framePeriodUs));
  s.user = user_;
  s.expert = r.frames[k];  // the expert plays the routine in time: a ghost to follow
  s.showExpert = true;
  putView(s.routineName, r.name);
  const RoutineStep* step = nullptr;
  for (const RoutineStep& st : r.steps)
    if (k >= st.firstFrame && k <= st.lastFrame) step = &st;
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
        elapsed >= static_cast<std::int64_t>(r.frames.size()) * settings_.framePeriodUs
            ? "Well done: relax"
            : "Follow the expert");
  s.progress = std::clamp(
      static_cast<float>(elapsed) /
          static_cast<float>(static_cast<std::int64_t>(r.frames.size()) * settings_.framePeriodUs),
      0.0f, 1.0f);
  s.worstLimb.clear();
  if (kiosk_.sessionFeedback()) {
    grading_.liveScores(s.limbScores);
    std::array<std::size_t, 1> worst{};
    if (grading_.pushed() >= 15 && grading_.worstLiveLimbs(worst) == 1 &&
        s.limbScores[worst[0]] < kPointOutBelow)
      putView(s.worstLimb, limbName(worst[0]));
  } else {
    s.limbScores.fill(display::kUngraded);  // the paper's control condition: no colours
  }
  std::size_t back = 0;
  const std::uint32_t lost = kiosk_.lostDuringSession();
  if (pausedForAbsence(nowUs)) {
    put(s.notice, "Paused: nobody in view. Step in front of the sensors to go on");
  } else if (lost != 0) {
    std::size_t gone = 0;
    while (gone < sensors_ && !(lost & (1u << gone))) ++gone;
    std::size_t still = 0;
    while (still < sensors_ && !(kiosk_.present() & (1u << still))) ++still;
    put(s.notice, "Sensor %zu lost: going on with sensor %zu", gone + 1, still + 1);
  } else if (kiosk_.backNotice(nowUs, back)) {
    put(s.notice, "Sensor %zu is back", back + 1);
  } else {
    s.notice.clear();
  }
}

void FrameLoop::fillResult() noexcept {
  auto& s = as<display::ResultScreen>(screens_[kResult]);
  putView(s.routineName, routines_[selected_].name);
  s.sessionCost = outcome_.sessionCost;
  // Only the limbs that were off are named. The strings move between the list and a spare
  // list (their buffers with them), so that neither shrinking nor growing allocates.
  std::size_t bad = 0;
  while (bad < outcome_.worstLimbs.size() && outcome_.worstScores[bad] < kPointOutBelow) ++bad;
  while (s.worstLimbs.size() > bad) {
    spareLimbNames_.push_back(std::move(s.worstLimbs.back()));
    s.worstLimbs.pop_back();
  }
  while (s.worstLimbs.size() < bad && !spareLimbNames_.empty()) {
    s.worstLimbs.push_back(std::move(spareLimbNames_.back()));
    spareLimbNames_.pop_back();
  }
  for (std::size_t i = 0; i < s.worstLimbs.size(); ++i)
    putView(s.worstLimbs[i], limbName(outcome_.worstLimbs[i]));
  // The stored history's trend (SPEC §8) once the writer has committed this session; until then,
  // and without a database, this run's own sessions.
  if (ports_.sessions && ports_.sessions->latestProgress(progress_) &&
      progress_.profileId == profileId_ &&
      std::string_view(progress_.routineId.data()) == routines_[selected_].id) {
    store::showProgress(progress_, s);
    return;
  }
  s.costHistory.assign(costHistory_.begin(), costHistory_.end());
  s.verdict = display::TrendVerdict::NotEnoughData;
}

void FrameLoop::fillMessage() noexcept {
  using display::MessageKind;
  auto& s = as<display::MessageScreen>(screens_[kMessage]);
  const std::size_t k = kiosk_.messageSensor();
  const char* where = k < sensors_ ? ports_.sources[k]->info().bus.c_str() : "";
  switch (kiosk_.messageTopic()) {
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
    case kiosk::MessageTopic::Error:
      s.kind = MessageKind::Error;
      put(s.title, "Something went wrong");
      put(s.lines[0], "Press start to go on.");
      s.lines[1].clear();
      break;
  }
}

// While the session is closed off the loop (a moment; seconds for a long routine on a slow box).
void FrameLoop::fillScoring() noexcept {
  auto& s = as<display::MessageScreen>(screens_[kMessage]);
  s.kind = display::MessageKind::Info;
  put(s.title, "Scoring your session...");
  put(s.lines[0], "%zu frames graded. The result follows in a moment.", outcome_.frames);
  s.lines[1].clear();
}

// Technician mode (SPEC §9): what to press, the take as it is recorded, and where it went.
void FrameLoop::fillTechnician(std::int64_t nowUs) noexcept {
  using display::MessageKind;
  using kiosk::RecordStep;
  const RecordStep step = kiosk_.recordStep();
  if (step == RecordStep::Countdown) {
    auto& c = as<display::CountdownScreen>(screens_[kCountdown]);
    const std::int64_t left = settings_.timings.countdownUs - (nowUs - kiosk_.enteredUs());
    c.secondsLeft = static_cast<int>(std::max<std::int64_t>(0, (left + 999'999) / 1'000'000));
    put(c.routineName, "Recording an expert");
    put(c.hint, "Expert: stand still in the start pose for the first second");
    current_ = kCountdown;
    return;
  }
  if (step == RecordStep::Recording) {
    auto& s = as<display::SessionScreen>(screens_[kSession]);
    const std::int64_t elapsed = kiosk_.recordingElapsedUs(nowUs);
    s.user = user_;
    s.showExpert = false;
    s.viewYawDeg = display::kThreeQuarterYawDeg;
    s.limbScores.fill(display::kUngraded);
    put(s.routineName, "Recording");
    put(s.stepCaption, "Step %zu. NEXT: a new step begins. START: stop", kiosk_.stepsMarked() + 1);
    const auto room = static_cast<float>(std::max<std::size_t>(settings_.recordMaxFrames, 1));
    s.progress = std::clamp(static_cast<float>(recorder_.frames()) / room, 0.0f, 1.0f);
    s.worstLimb.clear();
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
      put(m.lines[1], "NEXT now: leave. Saved into %s", settings_.recordFolder.c_str());
      break;
    case RecordStep::Saving:
      m.kind = MessageKind::Info;
      put(m.title, "Saving the recording...");
      put(m.lines[0], "%zu frames", recorder_.frames());
      m.lines[1].clear();
      break;
    case RecordStep::Saved:
      m.kind = MessageKind::Success;
      put(m.title, "Saved: %s", take_.name.data());
      put(m.lines[0], "%.1f s, %zu step%s, in %s", take_.seconds, take_.steps,
          take_.steps == 1 ? "" : "s", take_.where.data());
      put(m.lines[1], "%s", "Listed after the next restart. Trusted on this box only.");
      break;
    case RecordStep::Failed:
      m.kind = MessageKind::Error;
      put(m.title, "The recording was not saved");
      put(m.lines[0], "%s", take_.where.data());
      put(m.lines[1], "Press a button to go back.");
      break;
    case RecordStep::Countdown:
    case RecordStep::Recording:
      break;
  }
}

}  // namespace tandem::loop
