#include "loop/sensor_intake.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::loop {

namespace {

float angleDegrees(const Vec3& a, const Vec3& b) noexcept {
  const float c = a.normalized().dot(b.normalized());
  return std::acos(std::clamp(c, -1.0f, 1.0f)) * 57.29578f;
}

}  // namespace

Result<void> SensorIntake::configure(const LoopContext& loop) {
  frames_.resize(loop.sensors);
  for (std::size_t s = 0; s < loop.sensors; ++s) {
    const FrameSource& src = *loop.ports.sources[s];
    auto t = TrackingStage::create(src);
    if (!t) return std::unexpected(t.error());
    tracking_.push_back(std::move(*t));
    if (src.level() == SourceLevel::Depth) frames_[s].depth.configure(src.intrinsics());
  }
  return {};
}

std::int64_t SensorIntake::deadlineUs(std::int64_t nowUs, const LoopContext& loop) const noexcept {
  std::int64_t deadline = kNever;
  for (FrameSource* s : loop.ports.sources) deadline = std::min(deadline, s->nextDueUs(nowUs));
  for (std::size_t s = 0; s < loop.sensors; ++s) {
    if (loop.kiosk.present() & (1u << s))
      deadline = std::min(deadline, lastFrameUs_[s] + loop.settings.lostAfterUs);
  }
  return deadline;
}

void SensorIntake::take(std::int64_t nowUs, FramePairing& pairing, LoopContext& loop) noexcept {
  const InstalledCalibration& installed = loop.calibrated;
  for (std::size_t s = 0; s < loop.sensors; ++s) {
    FrameSource& source = *loop.ports.sources[s];
    bool got = false;
    {
      StageTimer t(loop.timings, Stage::Sensors);
      got = source.take(frames_[s]);
    }
    if (!got) continue;
    ++loop.counters.framesPerSensor[s];
    lastFrameUs_[s] = nowUs;
    // Replaced (another serial on its port): its calibration is void at once.
    if ((installed.usable & (1u << s)) && source.calibrationInvalid())
      voidCalibration(s, "replaced", nowUs, loop);
    if (!(loop.kiosk.present() & (1u << s))) {
      loop.log(service::LogLevel::Notice, "sensor {} ({}) is back", s + 1, source.info().bus);
      // Its tracker forgets the person it had: who stands there now starts afresh.
      tracking_[s].reset();
      loop.apply(loop.kiosk.onSensorBack(s, nowUs), nowUs);
      // It rejoins the voting unless it moved since the calibration (SPEC §5, §12); then the
      // screen asks for a new calibration (after the notice that it is back, which it replaces).
      const auto g = source.gravity();
      if ((installed.usable & (1u << s)) && g && installed.gravityAtCalibration[s] &&
          angleDegrees(*g, *installed.gravityAtCalibration[s]) > loop.settings.movedDegrees) {
        voidCalibration(s, "moved", nowUs, loop);
      }
    }
    const Skeleton* skel = nullptr;
    {
      StageTimer t(loop.timings, Stage::Tracking);
      skel = &tracking_[s].skeletonOf(frames_[s], source.gravity());
    }
    lastSeen_[s] = *skel;
    StageTimer t(loop.timings, Stage::Pairing);
    pairing.offer(s, *skel, nowUs, frames_[s].arrivalNs);
  }
}

// A moved or replaced sensor leaves the voting, and the box asks to be calibrated again (the next
// start calibrates first), rather than going on silently without it for good.
void SensorIntake::voidCalibration(std::size_t s, const char* why, std::int64_t nowUs,
                                   LoopContext& loop) noexcept {
  loop.calibrated.usable &= ~(1u << s);
  loop.log(service::LogLevel::Warning, "sensor {} ({}) {}: the calibration is void", s + 1,
           loop.ports.sources[s]->info().bus, why);
  loop.apply(loop.kiosk.onCalibrationVoid(s, nowUs), nowUs);
}

void SensorIntake::checkPresence(std::int64_t nowUs, LoopContext& loop) noexcept {
  for (std::size_t s = 0; s < loop.sensors; ++s) {
    if (!(loop.kiosk.present() & (1u << s))) continue;
    const SensorState st = loop.ports.sources[s]->counters().state;
    if (nowUs - lastFrameUs_[s] >= loop.settings.lostAfterUs || st == SensorState::Disconnected ||
        st == SensorState::Failed) {
      ++loop.counters.losses[s];
      loop.log(service::LogLevel::Warning, "sensor {} ({}) lost: no frame for {} ms", s + 1,
               loop.ports.sources[s]->info().bus, (nowUs - lastFrameUs_[s]) / 1000);
      if (loop.kiosk.state() == kiosk::State::Session) loop.session.outcome.sensorsLost |= 1u << s;
      loop.apply(loop.kiosk.onSensorLost(s, nowUs), nowUs);
    }
  }
}

}  // namespace tandem::loop
