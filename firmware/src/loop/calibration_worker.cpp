#include "loop/calibration_worker.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <vector>

namespace tandem::loop {

void reserveIdentities(SensorIdentities& ids) {
  for (SensorIdentity& id : ids) {
    id.serial.reserve(kIdentityChars);
    id.port.reserve(kIdentityChars);
  }
}

CalibrationWorker::CalibrationWorker(std::size_t sensors, std::size_t maxFrames, Store store)
    : store_(std::move(store)),
      sensors_(std::min(sensors, kMaxSensors)),
      eventFd_(eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)),
      queued_(sensors, maxFrames),
      working_(sensors, maxFrames) {
  result_.emplace(fail(ErrorCode::Refused, std::string(256, ' ')));  // room for a reason
  for (SensorIdentities* ids : {&queuedSensors_, &storeSensors_, &workingSensors_, &resultSensors_})
    reserveIdentities(*ids);
  thread_ = std::thread([this] { run(); });
}

CalibrationWorker::~CalibrationWorker() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
  if (eventFd_ >= 0) close(eventFd_);
}

std::uint64_t CalibrationWorker::solve(const Calibrator& calibrator,
                                       const CalibrationOptions& options, std::optional<Vec3> up,
                                       std::span<const SensorIdentity> sensors) noexcept {
  std::uint64_t generation = 0;
  {
    std::lock_guard lock(mutex_);
    queued_ = calibrator;  // within the capacity reserved at construction
    options_ = options;
    up_ = up;
    for (std::size_t s = 0; s < sensors_; ++s) {
      SensorIdentity& id = queuedSensors_[s];
      if (s < sensors.size()) {
        id = sensors[s];  // within the reserved capacity
      } else {
        id.serial.clear();
        id.port.clear();
        id.gravity.reset();
      }
    }
    generation = ++asked_;
  }
  cv_.notify_all();
  return generation;
}

void CalibrationWorker::cancel() noexcept {
  std::lock_guard lock(mutex_);
  cancelled_ = asked_;
}

bool CalibrationWorker::busy() const noexcept {
  std::lock_guard lock(mutex_);
  return solved_ < asked_;
}

bool CalibrationWorker::store(std::uint64_t generation, const Calibration& c) noexcept {
  {
    std::lock_guard lock(mutex_);
    // Only the result the loop took last, still the latest solve and not cancelled since: the
    // identities beside it are that solve's.
    if (generation != taken_ || generation != asked_ || generation == cancelled_) return false;
    toStore_ = c;
    storeSensors_ = resultSensors_;
  }
  cv_.notify_all();
  return true;
}

void CalibrationWorker::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait(lock, [&] { return quit_ || solved_ < asked_ || toStore_; });
    // An installed calibration is stored even when the kiosk stops right after installing it;
    // a solve nobody will take is not run.
    if (toStore_) {
      const Calibration c = *toStore_;
      const std::vector<SensorIdentity> sensors(storeSensors_.begin(),
                                                storeSensors_.begin() + static_cast<long>(sensors_));
      toStore_.reset();
      lock.unlock();
      if (store_) store_(c, sensors);
      lock.lock();
      continue;
    }
    if (quit_) return;
    const std::uint64_t generation = asked_;
    working_ = queued_;
    workingSensors_ = queuedSensors_;
    const CalibrationOptions options = options_;
    const std::optional<Vec3> up = up_;
    lock.unlock();
    Result<Calibration> r = working_.solve(options, up);
    lock.lock();
    result_ = std::move(r);
    resultSensors_ = workingSensors_;
    solved_ = generation;
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto w = write(eventFd_, &one, sizeof one);
  }
}

bool CalibrationWorker::takeResult(Solved& out) noexcept {
  std::uint64_t n = 0;
  [[maybe_unused]] const auto r = read(eventFd_, &n, sizeof n);
  std::lock_guard lock(mutex_);
  // Only the latest solve counts; a superseded or cancelled one is dropped.
  if (solved_ != asked_ || taken_ == solved_ || cancelled_ == solved_) return false;
  taken_ = solved_;
  out.generation = solved_;
  out.result = &*result_;
  out.sensors = std::span<const SensorIdentity>(resultSensors_.data(), sensors_);
  return true;
}

}  // namespace tandem::loop
