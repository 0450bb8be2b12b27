#include "loop/frame_loop.hpp"

#include <algorithm>

namespace tandem::loop {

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
    : clock_(clock),
      ports_(std::move(ports)),
      settings_(s),
      context_{clock_, settings_, ports_,    routines, ports_.sources.size(),
               kiosk_, *this,     counters_, timings_, {},
               {},     true},
      screens_(context_, {sensors_, calibration_, voting_, grading_, sessions_, recording_, cues_, exports_, repetitions_}) {}

FrameLoop::~FrameLoop() {
  stop();
}

Result<void> FrameLoop::configure() {
  const std::size_t sensors = context_.sensors;
  if (auto r = sensors_.configure(context_); !r) return r;
  if (auto g = grading_.configure(context_); !g) return g;
  if (auto c = cues_.configure(context_.routines); !c) return c;
  repetitions_.configure(context_.routines);
  speech_.configure(ports_.speech);
  pairing_.configure(sensors, settings_.framePeriodUs, settings_.pairingWaitUs);
  calibration_.configure(context_);
  kiosk_.configure(settings_.timings, sensors, context_.routines.size(), settings_.feedback);
  kiosk_.setNextButton(settings_.nextButton);
  sessions_.configure(context_);
  sessions_.setScorer(&cues_);
  kiosk_.setSessionLimit(settings_.sessionLimitUs);
  kiosk_.setRoutineLength(static_cast<std::int64_t>(context_.routines[0].frames.size()) *
                          settings_.framePeriodUs);
  if (auto r = recording_.configure(context_); !r) return r;
  screens_.reserve();
  return {};
}

Result<void> FrameLoop::start() {
  for (std::size_t s = 0; s < context_.sensors; ++s) {
    if (auto r = ports_.sources[s]->start(); !r) {
      return fail(r.error().code, "sensor " + std::to_string(s + 1) + " (" +
                                      ports_.sources[s]->info().bus + "): " + r.error().message);
    }
  }
  const std::int64_t now = clock_.nowUs();
  sensors_.start(now);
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
  calibration_.restore(c, gravityThen, context_);
}

void FrameLoop::run(const std::atomic<bool>& quit) noexcept {
  while (!quit.load(std::memory_order_relaxed)) step();
}

std::size_t FrameLoop::buildPollSet(std::int64_t nowUs, std::int64_t& deadlineUs) noexcept {
  std::size_t n = 0;
  auto add = [&](int fd, FdRole role, PipelineStage* stage = nullptr) {
    if (fd < 0 || n >= pollFds_.size()) return;
    pollFds_[n] = {fd, POLLIN, 0};
    pollRoles_[n] = role;
    pollStages_[n] = stage;
    ++n;
  };
  for (FrameSource* s : ports_.sources) add(s->readyFd(), FdRole::Source);
  deadlineUs = sensors_.deadlineUs(nowUs, context_);
  if (ports_.screen->busy()) add(ports_.screen->completionFd(), FdRole::Screen);
  for (InputPort* in : ports_.inputs) {
    add(in->fd(), FdRole::Input);
    deadlineUs = std::min(deadlineUs, in->nextDueUs());
  }
  for (PipelineStage* stage : pipeline_) add(stage->fd(), FdRole::Stage, stage);
  deadlineUs = std::min(deadlineUs, pairing_.deadlineUs());
  deadlineUs = std::min(deadlineUs, kiosk_.nextTimeoutUs());
  // While a flip is pending its completion wakes the loop; a redraw deadline would only spin.
  if (!ports_.screen->busy()) deadlineUs = std::min(deadlineUs, redrawDueUs());
  return n;
}

void FrameLoop::step() noexcept {
  ++counters_.iterations;
  std::int64_t deadline = kNever;
  const std::size_t n = buildPollSet(clock_.nowUs(), deadline);
  const int ready = clock_.wait(std::span(pollFds_.data(), n), deadline);
  StepMeter meter;
  meter.start();
  if (ready < 0) ++counters_.pollErrors;
  std::int64_t now = clock_.nowUs();

  bool screenReady = false;
  std::array<bool, std::tuple_size_v<decltype(pipeline_)>> stageReady{};
  for (std::size_t i = 0; i < n && ready > 0; ++i) {
    if (!(pollFds_[i].revents & (POLLIN | POLLERR | POLLHUP))) continue;
    if (pollRoles_[i] == FdRole::Screen) screenReady = true;
    for (std::size_t k = 0; k < pipeline_.size(); ++k)
      stageReady[k] = stageReady[k] || (pollStages_[i] == pipeline_[k]);
  }
  if (screenReady && ports_.screen->onCompletion()) frameShown(now);

  takeButtons(now);
  checkInputs(now);
  sessions_.takeRoster(context_);
  sensors_.take(now, pairing_, context_);
  sensors_.checkPresence(now, context_);
  if (pairing_.ready(kiosk_.present(), now)) runPipeline(now);
  for (std::size_t k = 0; k < pipeline_.size(); ++k)
    if (stageReady[k]) pipeline_[k]->onReady(now, context_);
  for (PipelineStage* stage : pipeline_) stage->afterStep(now, context_);
  apply(kiosk_.tick(now), now);

  now = clock_.nowUs();
  const bool due = now >= redrawDueUs();
  const std::int64_t drawStartNs = monotonicNowNs();
  if ((context_.dirty || due) && !ports_.screen->busy()) draw(now);
  const std::int64_t drawNs = monotonicNowNs() - drawStartNs;
  feedWatchdog(now);
  noteStep(meter.elapsed(), drawNs);
}

void FrameLoop::noteStep(const StepCost& cost, std::int64_t drawNs) noexcept {
  timings_.stepCpu.record(static_cast<double>(cost.cpuNs) * 1e-3);
  if (cost.blocks > 0) ++counters_.blockingSteps;
  const std::int64_t stepUs = cost.wallNs / 1000;
  if (stepUs > counters_.longestStepUs) {
    counters_.longestStepUs = stepUs;
    counters_.longestStepDrawUs = drawNs / 1000;
    counters_.longestStepObserverUs = stepObserverNs_ / 1000;
    counters_.longestStepState = kiosk_.state();
    counters_.longestStepCpuUs = cost.cpuNs / 1000;
    counters_.longestStepOffCpuUs = cost.offCpuNs() / 1000;
    counters_.longestStepBlocks = cost.blocks;
  }
  if (cost.cpuNs / 1000 > counters_.costliestStepCpuUs) {
    counters_.costliestStepCpuUs = cost.cpuNs / 1000;
    counters_.costliestStepWallUs = stepUs;
    counters_.costliestStepState = kiosk_.state();
  }
  stepObserverNs_ = 0;
}

void FrameLoop::runPipeline(std::int64_t nowUs) noexcept {
  FrameContext frame;
  frame.nowUs = nowUs;
  std::int64_t arrival = 0;
  {
    StageTimer t(timings_, Stage::Pairing);
    frame.included = pairing_.take(std::span(fused_.data(), context_.sensors), arrival);
    frame.included &= kiosk_.present();
  }
  frame.perSensor = std::span<const Skeleton>(fused_.data(), context_.sensors);
  ++counters_.fused;
  fusedArrivalNs_ = arrival;
  context_.dirty = true;
  for (PipelineStage* stage : pipeline_) stage->onFrame(frame, context_);
}

// The kiosk's actions go to the session keeper, then to every stage in pipeline order.
void FrameLoop::apply(kiosk::Actions a, std::int64_t nowUs) noexcept {
  sessions_.onActions(a, nowUs, context_);
  for (PipelineStage* stage : pipeline_) stage->onActions(a, nowUs, context_);
  if (!a.none()) context_.dirty = true;  // e.g. a profile or routine picked, a take's step
  if (kiosk_.state() != lastState_) {
    if (ports_.observer) {
      const std::int64_t t0 = monotonicNowNs();
      ports_.observer->onState(lastState_, kiosk_.state(), nowUs);
      stepObserverNs_ += monotonicNowNs() - t0;
    }
    lastState_ = kiosk_.state();
    context_.dirty = true;
  }
}

void FrameLoop::takeButtons(std::int64_t nowUs) noexcept {
  for (InputPort* in : ports_.inputs) {
    kiosk::ButtonEvent e;
    while (in->next(nowUs, e)) {
      apply(kiosk_.onButton(e), nowUs);
      context_.dirty = true;  // a press may change what the screen shows within a state
    }
  }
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
    context_.log(lost ? service::LogLevel::Warning : service::LogLevel::Notice,
                 lost ? "button input {} unplugged: opened again when it is back"
                      : "button input {} is back",
                 i + 1);
    apply(lost ? kiosk_.onInputLost(i, nowUs) : kiosk_.onInputBack(i, nowUs), nowUs);
  }
}

std::int64_t FrameLoop::redrawDueUs() const noexcept {
  // While sensor frames flow they pace the screen; without them (countdown, messages, no sensor)
  // it is redrawn when a frame and a pairing wait went by with none.
  return lastDrawUs_ + settings_.framePeriodUs + settings_.pairingWaitUs;
}

void FrameLoop::draw(std::int64_t nowUs) noexcept {
  const display::Screen* screen = nullptr;
  {
    StageTimer t(timings_, Stage::Screen);
    screen = &screens_.fill(nowUs);
  }
  if (const auto* session = std::get_if<display::SessionScreen>(screen))
    speech_.onSessionFrame(*session, kiosk_.speechMuted(), nowUs);
  // The frame carries the newest sensor frame processed: its latency ends at this frame's flip.
  drawnArrivalNs_ = context_.dirty && fusedArrivalNs_ != kNever ? fusedArrivalNs_ : 0;
  fusedArrivalNs_ = kNever;
  bool onScreen = false;
  {
    StageTimer t(timings_, Stage::Render);
    onScreen = ports_.screen->show(*screen);
  }
  ++counters_.drawn;
  lastDrawUs_ = nowUs;
  context_.dirty = false;
  pendingArrivalNs_ = drawnArrivalNs_;
  pendingState_ = kiosk_.state();
  if (onScreen) frameShown(clock_.nowUs());
}

void FrameLoop::frameShown(std::int64_t nowUs) noexcept {
  ++counters_.shown;
  lastShownUs_ = nowUs;
  if (pendingArrivalNs_ > 0) {
    timings_.latency.record(static_cast<double>(monotonicNowNs() - pendingArrivalNs_) * 1e-3);
    pendingArrivalNs_ = 0;
  }
  if (ports_.observer) {
    const std::int64_t t0 = monotonicNowNs();
    ports_.observer->onShown(counters_.shown, pendingState_);
    stepObserverNs_ += monotonicNowNs() - t0;
  }
}

void FrameLoop::feedWatchdog(std::int64_t nowUs) noexcept {
  if (!ports_.watchdog) return;
  // Fed only while frames reach the screen (SPEC §10, §12): a stalled loop, a screen that never
  // completes a flip, or a hung renderer stop the feeding and systemd restarts the service.
  if (nowUs - lastShownUs_ > settings_.watchdogWindowUs) return;
  // Four feeds a window, of the loop's time or of real time, whichever passes first: systemd
  // counts real time, also where a simulated clock runs slower.
  const std::int64_t realNs = monotonicNowNs();
  const std::int64_t quarterUs = settings_.watchdogWindowUs / 4;
  if (nowUs - lastFedUs_ < quarterUs && realNs - lastFedNs_ < quarterUs * 1000) return;
  ports_.watchdog->feed();
  lastFedUs_ = nowUs;
  if (lastFedNs_ > 0)
    counters_.watchdogMaxGapUs = std::max(counters_.watchdogMaxGapUs, (realNs - lastFedNs_) / 1000);
  lastFedNs_ = realNs;
  ++counters_.watchdogFeeds;
}

}  // namespace tandem::loop
