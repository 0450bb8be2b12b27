#include "loop/frame_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <thread>

#include "core/body_frame.hpp"
#include "core/routine_file.hpp"

namespace tandem::loop {

namespace {

// Elapsed real time of a stage, for the counters (always real time, also under SimulatedClock).
class StageTimer {
 public:
  explicit StageTimer(Histogram& h) noexcept : h_(h), t0_(monotonicNowNs()) {}
  ~StageTimer() { h_.record(static_cast<double>(monotonicNowNs() - t0_) * 1e-3); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  Histogram& h_;
  std::int64_t t0_;
};

float angleDegrees(const Vec3& a, const Vec3& b) noexcept {
  const float c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0f, 1.0f)) * 57.29578f;
}

}  // namespace

Result<std::unique_ptr<FrameLoop>> FrameLoop::create(Clock& clock, LoopPorts ports,
                                                     std::span<const Routine> routines,
                                                     const LoopSettings& settings) {
  if (ports.sources.empty())
    return fail(ErrorCode::InvalidArgument, "the loop needs at least one sensor");
  if (ports.sources.size() > kMaxSensors)
    return fail(ErrorCode::InvalidArgument, "at most " + std::to_string(kMaxSensors) + " sensors");
  if (ports.screen == nullptr) return fail(ErrorCode::InvalidArgument, "the loop needs a screen");
  std::unique_ptr<FrameLoop> loop(new FrameLoop(clock, std::move(ports), routines, settings));
  if (auto c = loop->configure(); !c) return std::unexpected(c.error());
  return loop;
}

FrameLoop::FrameLoop(Clock& clock, LoopPorts ports, std::span<const Routine> routines,
                     const LoopSettings& s)
    : clock_(clock), ports_(std::move(ports)), routines_(routines), settings_(s) {}

FrameLoop::~FrameLoop() {
  stop();
}

Result<void> FrameLoop::configure() {
  sensors_ = ports_.sources.size();
  frames_.resize(sensors_);
  for (std::size_t s = 0; s < sensors_; ++s) {
    const FrameSource& src = *ports_.sources[s];
    auto t = TrackingStage::create(src);
    if (!t) return std::unexpected(t.error());
    tracking_.push_back(std::move(*t));
    if (src.level() == SourceLevel::Depth) frames_[s].depth.configure(src.intrinsics());
  }
  if (auto g = grading_.configure(routines_, settings_.dtwWindow); !g) return g;
  gradingWorker_ = std::make_unique<GradingWorker>(grading_);
  pairing_.configure(sensors_, settings_.framePeriodUs, settings_.pairingWaitUs);
  calibrator_.emplace(sensors_, settings_.calibrationFrames);
  worker_ = std::make_unique<CalibrationWorker>(sensors_, settings_.calibrationFrames,
                                                ports_.storeCalibration);
  calibrationReason_.reserve(256);
  costHistory_.reserve(256);
  routineHashes_.clear();
  for (const Routine& r : routines_) routineHashes_.push_back(contentHash(r));
  kiosk_.configure(settings_.timings, sensors_, routines_.size(), settings_.feedback);
  kiosk_.setNextButton(settings_.nextButton);
  profileId_ = ports_.profileId;
  if (ports_.roster) {
    // Loaded before the roster watch returned from start(); the lock is only held while it
    // replaces the snapshot, so a few tries see it.
    for (int i = 0; i < 1000 && !ports_.roster->latest(roster_, 0); ++i) std::this_thread::yield();
    profileId_ = roster_.lastPicked;
    const std::size_t at = roster_.indexOf(profileId_);
    profileId_ = roster_.count > 0 ? roster_.profiles[at].id : store::kGuestProfileId;
    kiosk_.setProfiles(roster_.count, at);
  }
  kiosk_.setSessionLimit(settings_.sessionLimitUs);
  kiosk_.setRoutineLength(static_cast<std::int64_t>(routines_[0].frames.size()) *
                          settings_.framePeriodUs);
  if (!settings_.recordFolder.empty()) {
    if (auto r = recorder_.configure(settings_.recordMaxFrames); !r) return r;
    saver_ = std::make_unique<RecordingSaver>(settings_.recordFolder);
    kiosk_.setRecordingAvailable(true);
  }
  reserveScreens();
  return {};
}

Result<void> FrameLoop::start() {
  for (std::size_t s = 0; s < sensors_; ++s) {
    if (auto r = ports_.sources[s]->start(); !r) {
      return fail(r.error().code, "sensor " + std::to_string(s + 1) + " (" +
                                      ports_.sources[s]->info().bus + "): " + r.error().message);
    }
  }
  const std::int64_t now = clock_.nowUs();
  lastFrameUs_.fill(now);  // every sensor gets lostAfter to deliver its first frame
  lastShownUs_ = now;
  started_ = true;
  if (ports_.watchdog) ports_.watchdog->ready();
  return {};
}

void FrameLoop::stop() noexcept {
  if (!started_) return;
  if (ports_.watchdog) ports_.watchdog->stopping();
  for (FrameSource* s : ports_.sources) s->stop();
  started_ = false;
}

void FrameLoop::restoreCalibration(const Calibration& c,
                                   std::span<const std::optional<Vec3>> gravityThen) noexcept {
  if (c.sensorCount != sensors_) return;
  calibration_ = c;
  voting_.configure(sensors_, c.limbLengths);
  usable_ = (sensors_ >= 32 ? ~0u : (1u << sensors_) - 1u);
  for (std::size_t s = 0; s < sensors_ && s < gravityThen.size(); ++s)
    gravityAtCalibration_[s] = gravityThen[s];
  kiosk_.setCalibrated(true);
}

void FrameLoop::run(const std::atomic<bool>& quit) noexcept {
  while (!quit.load(std::memory_order_relaxed)) step();
}

std::size_t FrameLoop::buildPollSet(std::int64_t nowUs, std::int64_t& deadlineUs) noexcept {
  std::size_t n = 0;
  auto add = [&](int fd, FdRole role) {
    if (fd < 0 || n >= pollFds_.size()) return;
    pollFds_[n] = {fd, POLLIN, 0};
    pollRoles_[n] = role;
    ++n;
  };
  deadlineUs = kNever;
  for (FrameSource* s : ports_.sources) {
    add(s->readyFd(), FdRole::Source);
    deadlineUs = std::min(deadlineUs, s->nextDueUs(nowUs));
  }
  if (ports_.screen->busy()) add(ports_.screen->completionFd(), FdRole::Screen);
  for (InputPort* in : ports_.inputs) {
    add(in->fd(), FdRole::Input);
    deadlineUs = std::min(deadlineUs, in->nextDueUs());
  }
  add(worker_->fd(), FdRole::Worker);
  if (gradingWorker_->busy()) add(gradingWorker_->fd(), FdRole::Grading);
  if (saver_) add(saver_->fd(), FdRole::Saver);
  deadlineUs = std::min(deadlineUs, pairing_.deadlineUs());
  deadlineUs = std::min(deadlineUs, kiosk_.nextTimeoutUs());
  // While a flip is pending its completion wakes the loop; a redraw deadline would only spin.
  if (!ports_.screen->busy()) deadlineUs = std::min(deadlineUs, redrawDueUs());
  for (std::size_t s = 0; s < sensors_; ++s) {
    if (kiosk_.present() & (1u << s))
      deadlineUs = std::min(deadlineUs, lastFrameUs_[s] + settings_.lostAfterUs);
  }
  return n;
}

void FrameLoop::step() noexcept {
  ++counters_.iterations;
  std::int64_t deadline = kNever;
  const std::size_t n = buildPollSet(clock_.nowUs(), deadline);
  const int ready = clock_.wait(std::span(pollFds_.data(), n), deadline);
  const std::int64_t stepStartNs = monotonicNowNs();
  if (ready < 0) ++counters_.pollErrors;
  std::int64_t now = clock_.nowUs();

  bool screenReady = false, workerReady = false, saverReady = false, gradingReady = false;
  for (std::size_t i = 0; i < n && ready > 0; ++i) {
    if (!(pollFds_[i].revents & (POLLIN | POLLERR | POLLHUP))) continue;
    if (pollRoles_[i] == FdRole::Screen) screenReady = true;
    if (pollRoles_[i] == FdRole::Worker) workerReady = true;
    if (pollRoles_[i] == FdRole::Saver) saverReady = true;
    if (pollRoles_[i] == FdRole::Grading) gradingReady = true;
  }
  if (screenReady && ports_.screen->onCompletion()) frameShown(now);

  for (InputPort* in : ports_.inputs) {
    kiosk::ButtonEvent e;
    while (in->next(now, e)) {
      apply(kiosk_.onButton(e), now);
      dirty_ = true;  // a press may change what the screen shows within a state (idle's steps)
    }
  }
  checkInputs(now);
  takeRoster();

  takeFrames(now);
  checkPresence(now);
  if (pairing_.ready(kiosk_.present(), now)) processFused(now);
  if (workerReady) handleCalibrationResult(now);
  if (saverReady) handleSavedTake(now);
  if (gradingReady) handleGradingDone(now);
  // A take still being written (past its timeout) holds the recorder: no new take meanwhile.
  if (saver_) kiosk_.setRecordingAvailable(!saver_->busy());
  apply(kiosk_.tick(now), now);

  now = clock_.nowUs();
  const bool due = now >= redrawDueUs();
  if ((dirty_ || due) && !ports_.screen->busy()) draw(now);
  feedWatchdog(now);
  counters_.longestStepUs =
      std::max(counters_.longestStepUs, (monotonicNowNs() - stepStartNs) / 1000);
}

std::int64_t FrameLoop::redrawDueUs() const noexcept {
  // While sensor frames flow they pace the screen; without them (countdown, messages, no sensor)
  // it is redrawn when a frame and a pairing wait went by with none.
  return lastDrawUs_ + settings_.framePeriodUs + settings_.pairingWaitUs;
}

// A button input whose device went away has left the poll set (its fd is -1 then); the journal
// and the screen say so, and again when it is back.
void FrameLoop::checkInputs(std::int64_t nowUs) noexcept {
  for (std::size_t i = 0; i < ports_.inputs.size() && i < 32; ++i) {
    const std::uint32_t bit = 1u << i;
    const bool lost = !ports_.inputs[i]->healthy();
    if (lost == ((inputsLost_ & bit) != 0)) continue;
    inputsLost_ ^= bit;
    if (lost) ++counters_.inputLosses;
    if (ports_.log) {
      ports_.log->log(lost ? service::LogLevel::Warning : service::LogLevel::Notice,
                      lost ? "button input {} unplugged: opened again when it is back"
                           : "button input {} is back",
                      i + 1);
    }
    apply(lost ? kiosk_.onInputLost(i, nowUs) : kiosk_.onInputBack(i, nowUs), nowUs);
  }
}

// A roster changed off the loop (a profile added or renamed): copied in fixed storage, the pick
// kept by its id (the guest when it is gone).
void FrameLoop::takeRoster() noexcept {
  if (!ports_.roster || ports_.roster->version() == roster_.version) return;
  if (!ports_.roster->latest(roster_, roster_.version)) return;
  const std::size_t at = roster_.indexOf(profileId_);
  profileId_ = roster_.count > 0 ? roster_.profiles[at].id : store::kGuestProfileId;
  kiosk_.setProfiles(roster_.count, at);
  dirty_ = true;
}

void FrameLoop::takeFrames(std::int64_t nowUs) noexcept {
  for (std::size_t s = 0; s < sensors_; ++s) {
    bool got = false;
    {
      StageTimer t(timings_[Stage::Sensors]);
      got = ports_.sources[s]->take(frames_[s]);
    }
    if (!got) continue;
    ++counters_.framesPerSensor[s];
    lastFrameUs_[s] = nowUs;
    // Replaced (another serial on its port): its calibration is void at once.
    if ((usable_ & (1u << s)) && ports_.sources[s]->calibrationInvalid())
      voidCalibration(s, "replaced", nowUs);
    if (!(kiosk_.present() & (1u << s))) {
      // Back: it rejoins the voting unless it moved since the calibration (SPEC §5, §12).
      const auto g = ports_.sources[s]->gravity();
      if ((usable_ & (1u << s)) && g && gravityAtCalibration_[s] &&
          angleDegrees(*g, *gravityAtCalibration_[s]) > settings_.movedDegrees) {
        voidCalibration(s, "moved", nowUs);
      }
      if (ports_.log)
        ports_.log->log(service::LogLevel::Notice, "sensor {} ({}) is back", s + 1,
                        ports_.sources[s]->info().bus);
      // Its tracker forgets the person it had: who stands there now starts afresh.
      tracking_[s].reset();
      apply(kiosk_.onSensorBack(s, nowUs), nowUs);
    }
    const Skeleton* skel = nullptr;
    {
      StageTimer t(timings_[Stage::Tracking]);
      skel = &tracking_[s].skeletonOf(frames_[s], ports_.sources[s]->gravity());
    }
    lastSeen_[s] = *skel;
    StageTimer t(timings_[Stage::Pairing]);
    pairing_.offer(s, *skel, nowUs, frames_[s].arrivalNs);
  }
}

// A moved or replaced sensor leaves the voting, and the box asks to be calibrated again (the next
// start calibrates first), rather than going on silently without it for good.
void FrameLoop::voidCalibration(std::size_t s, const char* why, std::int64_t nowUs) noexcept {
  usable_ &= ~(1u << s);
  if (ports_.log)
    ports_.log->log(service::LogLevel::Warning, "sensor {} ({}) {}: the calibration is void", s + 1,
                    ports_.sources[s]->info().bus, why);
  apply(kiosk_.onCalibrationVoid(s, nowUs), nowUs);
}

void FrameLoop::checkPresence(std::int64_t nowUs) noexcept {
  for (std::size_t s = 0; s < sensors_; ++s) {
    if (!(kiosk_.present() & (1u << s))) continue;
    const SensorState st = ports_.sources[s]->counters().state;
    if (nowUs - lastFrameUs_[s] >= settings_.lostAfterUs || st == SensorState::Disconnected ||
        st == SensorState::Failed) {
      ++counters_.losses[s];
      if (ports_.log)
        ports_.log->log(service::LogLevel::Warning, "sensor {} ({}) lost: no frame for {} ms",
                        s + 1, ports_.sources[s]->info().bus, (nowUs - lastFrameUs_[s]) / 1000);
      if (kiosk_.state() == kiosk::State::Session) outcome_.sensorsLost |= 1u << s;
      apply(kiosk_.onSensorLost(s, nowUs), nowUs);
    }
  }
}

bool FrameLoop::sensorSeesUser(const Skeleton& s) const noexcept {
  std::size_t tracked = 0;
  for (TrackingState st : s.state) tracked += st == TrackingState::Tracked ? 1 : 0;
  return tracked >= settings_.minTrackedJoints;
}

void FrameLoop::processFused(std::int64_t nowUs) noexcept {
  std::uint32_t included = 0;
  std::int64_t arrival = 0;
  {
    StageTimer t(timings_[Stage::Pairing]);
    included = pairing_.take(std::span(perSensor_.data(), sensors_), arrival);
    included &= kiosk_.present();
  }
  ++counters_.fused;
  fusedArrivalNs_ = arrival;
  dirty_ = true;

  if (kiosk_.state() == kiosk::State::Calibrating &&
      kiosk_.calibrationStep() == kiosk::CalibrationStep::Collecting) {
    StageTimer t(timings_[Stage::Calibration]);
    bool all = true;
    for (std::size_t s = 0; s < sensors_; ++s) {
      const bool sees = (included & (1u << s)) && sensorSeesUser(perSensor_[s]);
      if (sees) ++seenFrames_[s];
      all = all && sees;
    }
    if (all) calibrator_->add(std::span<const Skeleton>(perSensor_.data(), sensors_));
    if (calibrator_->frames() >= settings_.calibrationFrames)
      apply(kiosk_.onCalibrationCollected(nowUs), nowUs);
  }

  if (!calibration_) return;
  bool inView = false;
  {
    StageTimer t(timings_[Stage::Voting]);
    for (std::size_t s = 0; s < sensors_; ++s) {
      const bool use = (included & usable_ & (1u << s)) != 0;
      inMain_[s] =
          use ? transformed(perSensor_[s], calibration_->sensorToMain[s]) : absentSkeleton();
    }
    const Skeleton& voted = voting_.vote(std::span<const Skeleton>(inMain_.data(), sensors_));
    inView = voted.anyTracked();
    if (inView) personSeenUs_ = nowUs;
    toBodyFrame(voted, calibration_->bodyFrame, user_);
    haveUser_ = inView || haveUser_;
    if (recorder_.recording()) {
      // The take in the main sensor's frame, timed by the loop's clock (the main sensor may be
      // the one missing, and the marks and the stop are the loop's times).
      Skeleton frame = voted;
      frame.timestampUs = nowUs;
      recorder_.push(frame);
      if (recorder_.overflowed()) apply(kiosk_.onRecordingFull(nowUs), nowUs);
    }
  }
  if (kiosk_.state() == kiosk::State::Session) {
    // Nobody in view: an empty room (or a frozen, all-Inferred skeleton) is not graded as a
    // statue; after a while the session ends unstored.
    if (nowUs - personSeenUs_ >= settings_.absentEndUs) {
      apply(kiosk_.onNobodyInView(nowUs), nowUs);
      return;
    }
    if (!inView) {
      ++counters_.pausedFrames;
      return;
    }
    StageTimer t(timings_[Stage::Grading]);
    grading_.push(user_);
    ++counters_.graded;
  }
  // The countdown's frames: the user stands in the start pose, and the session's noise floor is
  // measured on them when it begins (GradingStage::reset).
  if (kiosk_.state() == kiosk::State::Countdown) grading_.observeStill(user_);
}

void FrameLoop::handleCalibrationResult(std::int64_t nowUs) noexcept {
  const Result<Calibration>* r = nullptr;
  if (!worker_->takeResult(r)) return;
  // A result nobody waits for any more (the calibration failed or was left meanwhile) is neither
  // installed nor stored.
  if (kiosk_.state() != kiosk::State::Calibrating ||
      kiosk_.calibrationStep() != kiosk::CalibrationStep::Solving)
    return;
  if (*r) {
    calibration_ = **r;
    voting_.configure(sensors_, calibration_->limbLengths);
    usable_ = (sensors_ >= 32 ? ~0u : (1u << sensors_) - 1u);
    lastResidualMm_ = 0;
    for (std::size_t s = 1; s < sensors_; ++s)
      lastResidualMm_ = std::max(lastResidualMm_, calibration_->residualMm[s]);
    for (std::size_t s = 0; s < sensors_; ++s) {
      gravityAtCalibration_[s] = ports_.sources[s]->gravity();
      ports_.sources[s]->acknowledgeCalibration();  // a replaced sensor is calibrated now
    }
    worker_->store(*calibration_, std::span(gravityAtCalibration_.data(), sensors_));
    if (ports_.log)
      ports_.log->log(service::LogLevel::Notice, "calibrated: residual {} mm",
                      static_cast<double>(lastResidualMm_));
    apply(kiosk_.onCalibrationSolved(true, nowUs), nowUs);
  } else {
    const std::string& m = r->error().message;
    calibrationReason_.assign(m, 0, std::min(m.size(), calibrationReason_.capacity()));
    if (ports_.log)
      ports_.log->log(service::LogLevel::Warning, "calibration refused: {}",
                      std::string_view(calibrationReason_));
    apply(kiosk_.onCalibrationSolved(false, nowUs), nowUs);
  }
}

void FrameLoop::apply(kiosk::Actions a, std::int64_t nowUs) noexcept {
  using kiosk::Action;
  if (a.has(Action::CancelCalibration)) worker_->cancel();
  if (a.has(Action::BeginCalibration)) {
    if (worker_->busy()) worker_->cancel();
    calibrator_->clear();
    seenFrames_.fill(0);
    calibrationReason_.clear();
  }
  if (a.has(Action::SolveCalibration)) {
    std::optional<Vec3> up;
    if (auto g = ports_.sources[0]->gravity(); g && g->norm() > 1.0f) up = -g->normalized();
    worker_->solve(*calibrator_, settings_.calibration, up);
  }
  if (a.has(Action::NextRoutine)) {
    selected_ = kiosk_.selected();
    selectWanted_ = true;  // the grader's hold search, off the loop
    handOverGrading();
    kiosk_.setRoutineLength(static_cast<std::int64_t>(routines_[selected_].frames.size()) *
                            settings_.framePeriodUs);
  }
  if (a.has(Action::NextProfile) && roster_.count > 0) {
    profileId_ = roster_.profiles[std::min(kiosk_.profile(), roster_.count - 1)].id;
    if (ports_.roster) ports_.roster->remember(profileId_);
  }
  if (a.has(Action::BeginSession)) {
    grading_.reset();
    viewYaw_ = display::ViewYawEase{};  // each session starts from the default angle
    viewStep_ = kNoViewStep;
    outcome_ = SessionOutcome{};
    outcome_.feedback = kiosk_.sessionFeedback();
    sessionStartUs_ = nowUs;
    personSeenUs_ = nowUs;  // who pressed start gets the absence's time to step into view
    sessionStartUnixMs_ = std::chrono::duration_cast<std::chrono::milliseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count();
    outcome_.sensorsLost = (sensors_ >= 32 ? ~0u : (1u << sensors_) - 1u) & ~kiosk_.present();
  }
  if (a.has(Action::EndSession)) endSession();
  if (a.has(Action::AbandonSession)) {
    outcome_ = SessionOutcome{};  // nothing scored, nothing stored
    ++counters_.abandoned;
    if (ports_.log)
      ports_.log->log(service::LogLevel::Notice,
                      "session ended unstored: nobody in view for {} s",
                      settings_.absentEndUs / 1'000'000);
  }
  if (a.has(Action::BeginRecording)) {
    recorder_.start(nowUs);
    recordStartUs_ = nowUs;
  }
  if (a.has(Action::MarkStep)) recorder_.markStep(nowUs);
  if (a.has(Action::CancelRecording)) recorder_.stop(nowUs);
  if (a.has(Action::GiveUpSaving)) {
    take_ = SavedTake{};
    std::snprintf(take_.where.data(), take_.where.size(),
                  "the card did not finish writing within %lld s (the take may still appear)",
                  static_cast<long long>(settings_.timings.savingTimeoutUs / 1'000'000));
    if (ports_.log) ports_.log->log(service::LogLevel::Warning, "take not saved in time");
  }
  if (a.has(Action::EndRecording) && saver_) {
    recorder_.stop(nowUs);
    saver_->save(recorder_);  // the recorder is left alone until the saver's answer
  }
  if (!a.none()) dirty_ = true;  // e.g. a profile or routine picked, a take's step
  if (kiosk_.state() != lastState_) {
    if (ports_.observer) ports_.observer->onState(lastState_, kiosk_.state(), nowUs);
    lastState_ = kiosk_.state();
    dirty_ = true;
  }
}

void FrameLoop::handleSavedTake(std::int64_t nowUs) noexcept {
  const SavedTake* t = nullptr;
  if (!saver_ || !saver_->takeResult(t)) return;
  take_ = *t;  // the saver's thread told the journal (a path outgrows a log record's text)
  apply(kiosk_.onRecordingSaved(take_.ok, nowUs), nowUs);
  dirty_ = true;  // the screen says where it went
}

// The session is closed off the loop (a replay of it, GradingStage::finish); the kiosk shows
// "scoring" until handleGradingDone() has the result.
void FrameLoop::endSession() noexcept {
  outcome_.frames = grading_.pushed();
  outcome_.valid = outcome_.frames > 0;
  sessionEndUs_ = clock_.nowUs();
  finishWanted_ = true;
  handOverGrading();
}

// One job at a time: a session's close first (its result is awaited), then a routine picked.
void FrameLoop::handOverGrading() noexcept {
  if (finishWanted_ && gradingWorker_->finish()) finishWanted_ = false;
  if (selectWanted_ && gradingWorker_->select(selected_)) selectWanted_ = false;
  kiosk_.setGraderReady(!gradingWorker_->busy() && !finishWanted_ && !selectWanted_);
}

void FrameLoop::handleGradingDone(std::int64_t nowUs) noexcept {
  const GradingWorker::Job job = gradingWorker_->takeDone();
  if (job == GradingWorker::Job::Finish) {
    outcome_.sessionCost = grading_.sessionCost();
    grading_.worstLimbs(outcome_.worstLimbs);
    for (std::size_t i = 0; i < outcome_.worstLimbs.size(); ++i)
      outcome_.worstScores[i] = grading_.limbScores()[outcome_.worstLimbs[i]];
    if (outcome_.valid && costHistory_.size() < costHistory_.capacity())
      costHistory_.push_back(outcome_.sessionCost);
    if (outcome_.valid && ports_.sessions) storeSession();
    apply(kiosk_.onSessionScored(nowUs), nowUs);
  }
  handOverGrading();
}

// Hands the finished session to the database writer (SPEC §8): a fixed-size record, queued
// without allocating or waiting; the writer thread commits it and computes the trend.
void FrameLoop::storeSession() noexcept {
  store::SessionRecord r;
  r.profileId = profileId_;
  (void)store::SessionRecord::setText(r.routineId, routines_[selected_].id);
  (void)store::SessionRecord::setText(r.routineHash, routineHashes_[selected_]);
  r.startUnixMs = sessionStartUnixMs_;
  r.feedback = outcome_.feedback;
  r.durationS = static_cast<float>(sessionEndUs_ - sessionStartUs_) * 1e-6f;
  r.sessionCost = outcome_.sessionCost;
  r.jointCosts = grading_.jointCosts();
  r.limbScores = grading_.limbScores();
  if (!ports_.sessions->submit(r) && ports_.log) {
    (void)ports_.log->log(service::LogLevel::Warning,
                          "session not stored: the writer's queue is full");
  }
}

void FrameLoop::draw(std::int64_t nowUs) noexcept {
  const display::Screen* screen = nullptr;
  {
    StageTimer t(timings_[Stage::Screen]);
    screen = &fillScreen(nowUs);
  }
  // The frame carries the newest sensor frame processed: its latency ends at this frame's flip.
  drawnArrivalNs_ = dirty_ && fusedArrivalNs_ != kNever ? fusedArrivalNs_ : 0;
  fusedArrivalNs_ = kNever;
  bool onScreen = false;
  {
    StageTimer t(timings_[Stage::Render]);
    onScreen = ports_.screen->show(*screen);
  }
  ++counters_.drawn;
  lastDrawUs_ = nowUs;
  dirty_ = false;
  pendingArrivalNs_ = drawnArrivalNs_;
  if (onScreen) frameShown(clock_.nowUs());
}

void FrameLoop::frameShown(std::int64_t nowUs) noexcept {
  ++counters_.shown;
  lastShownUs_ = nowUs;
  if (pendingArrivalNs_ > 0) {
    timings_.latency.record(static_cast<double>(monotonicNowNs() - pendingArrivalNs_) * 1e-3);
    pendingArrivalNs_ = 0;
  }
  if (ports_.observer) ports_.observer->onShown(counters_.shown, kiosk_.state());
}

void FrameLoop::feedWatchdog(std::int64_t nowUs) noexcept {
  if (!ports_.watchdog) return;
  // Fed only while frames reach the screen (SPEC §10, §12): a stalled loop, a screen that never
  // completes a flip, or a hung renderer stop the feeding and systemd restarts the service.
  if (nowUs - lastShownUs_ > settings_.watchdogWindowUs) return;
  if (nowUs - lastFedUs_ < settings_.watchdogWindowUs / 4) return;
  ports_.watchdog->feed();
  lastFedUs_ = nowUs;
  const std::int64_t realNs = monotonicNowNs();
  if (lastFedNs_ > 0)
    counters_.watchdogMaxGapUs = std::max(counters_.watchdogMaxGapUs, (realNs - lastFedNs_) / 1000);
  lastFedNs_ = realNs;
  ++counters_.watchdogFeeds;
}

bool FrameLoop::pausedForAbsence(std::int64_t nowUs) const noexcept {
  return kiosk_.state() == kiosk::State::Session &&
         nowUs - personSeenUs_ >= settings_.absentPauseUs;
}

const display::Screen& FrameLoop::currentScreen() const noexcept {
  return screens_[current_];
}

}  // namespace tandem::loop
