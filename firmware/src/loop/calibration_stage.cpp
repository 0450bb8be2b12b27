#include "loop/calibration_stage.hpp"

#include <algorithm>

namespace tandem::loop {

void CalibrationStage::configure(const LoopContext& loop) {
  calibrator_.emplace(loop.sensors, loop.settings.calibrationFrames);
  worker_ = std::make_unique<CalibrationWorker>(loop.sensors, loop.settings.calibrationFrames,
                                                loop.ports.storeCalibration);
  reason_.reserve(256);
  solving_.configure(loop.clock);
  reserveIdentities(asking_);
}

void CalibrationStage::restore(const Calibration& c,
                               std::span<const std::optional<Vec3>> gravityThen,
                               LoopContext& loop) noexcept {
  if (c.sensorCount != loop.sensors) return;
  InstalledCalibration& installed = loop.calibrated;
  installed.calibration = c;
  installed.usable = loop.allSensors();
  ++installed.version;
  for (std::size_t s = 0; s < loop.sensors && s < gravityThen.size(); ++s)
    installed.gravityAtCalibration[s] = gravityThen[s];
  loop.kiosk.setCalibrated(true);
}

bool CalibrationStage::seesUser(const Skeleton& s, const LoopContext& loop) const noexcept {
  std::size_t tracked = 0;
  for (TrackingState st : s.state) tracked += st == TrackingState::Tracked ? 1 : 0;
  return tracked >= loop.settings.minTrackedJoints;
}

void CalibrationStage::onFrame(FrameContext& frame, LoopContext& loop) noexcept {
  if (loop.kiosk.state() != kiosk::State::Calibrating ||
      loop.kiosk.calibrationStep() != kiosk::CalibrationStep::Collecting)
    return;
  StageTimer t(loop.timings, Stage::Calibration);
  bool all = true;
  for (std::size_t s = 0; s < loop.sensors; ++s) {
    const bool sees = (frame.included & (1u << s)) && seesUser(frame.perSensor[s], loop);
    if (sees) ++seen_[s];
    all = all && sees;
  }
  if (all) calibrator_->add(frame.perSensor.first(loop.sensors));
  if (calibrator_->frames() >= loop.settings.calibrationFrames)
    loop.apply(loop.kiosk.onCalibrationCollected(frame.nowUs), frame.nowUs);
}

void CalibrationStage::onActions(kiosk::Actions a, std::int64_t, LoopContext& loop) noexcept {
  using kiosk::Action;
  if (a.has(Action::CancelCalibration)) worker_->cancel();
  if (a.has(Action::BeginCalibration)) {
    if (worker_->busy()) worker_->cancel();
    calibrator_->clear();
    seen_.fill(0);
    reason_.clear();
  }
  if (a.has(Action::SolveCalibration)) {
    // Who is on each port now, not who was at start: a sensor swapped or replugged since is
    // stored as the one the frames came from.
    for (std::size_t s = 0; s < loop.sensors; ++s) {
      const FrameSource& source = *loop.ports.sources[s];
      source.identityNow(asking_[s].serial, asking_[s].port);
      asking_[s].gravity = source.gravity();
    }
    std::optional<Vec3> up;
    if (const auto& g = asking_[0].gravity; g && g->norm() > 1.0f) up = -g->normalized();
    worker_->solve(*calibrator_, loop.settings.calibration, up,
                   std::span(asking_.data(), loop.sensors));
    solving_.whileBusy(true);
  }
}

void CalibrationStage::onReady(std::int64_t nowUs, LoopContext& loop) noexcept {
  solving_.whileBusy(worker_->busy());
  CalibrationWorker::Solved solved;
  if (!worker_->takeResult(solved)) return;
  const Result<Calibration>* r = solved.result;
  // A result nobody waits for any more (the calibration failed or was left meanwhile) is neither
  // installed nor stored.
  if (loop.kiosk.state() != kiosk::State::Calibrating ||
      loop.kiosk.calibrationStep() != kiosk::CalibrationStep::Solving)
    return;
  if (*r) {
    install(solved, loop, nowUs);
    return;
  }
  const std::string& m = r->error().message;
  reason_.assign(m, 0, std::min(m.size(), reason_.capacity()));
  loop.log(service::LogLevel::Warning, "calibration refused: {}", std::string_view(reason_));
  loop.apply(loop.kiosk.onCalibrationSolved(false, nowUs), nowUs);
}

void CalibrationStage::install(const CalibrationWorker::Solved& solved, LoopContext& loop,
                               std::int64_t nowUs) noexcept {
  const Calibration& c = **solved.result;
  InstalledCalibration& installed = loop.calibrated;
  installed.calibration = c;
  installed.usable = loop.allSensors();
  ++installed.version;
  residualMm_ = 0;
  for (std::size_t s = 1; s < loop.sensors; ++s)
    residualMm_ = std::max(residualMm_, c.residualMm[s]);
  for (std::size_t s = 0; s < loop.sensors; ++s) {
    installed.gravityAtCalibration[s] =
        s < solved.sensors.size() ? solved.sensors[s].gravity : std::nullopt;
    loop.ports.sources[s]->acknowledgeCalibration();  // a replaced sensor is calibrated now
  }
  worker_->store(solved.generation, *installed.calibration);
  loop.log(service::LogLevel::Notice, "calibrated: residual {} mm",
           static_cast<double>(residualMm_));
  loop.apply(loop.kiosk.onCalibrationSolved(true, nowUs), nowUs);
}

}  // namespace tandem::loop
