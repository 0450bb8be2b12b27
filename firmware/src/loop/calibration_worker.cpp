#include "loop/calibration_worker.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>

namespace tandem::loop {

CalibrationWorker::CalibrationWorker(std::size_t sensors, std::size_t maxFrames, Store store)
    : store_(std::move(store)),
      eventFd_(eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)),
      queued_(sensors, maxFrames),
      working_(sensors, maxFrames) {
  result_.emplace(fail(ErrorCode::Refused, std::string(256, ' ')));  // room for a reason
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
                                       const CalibrationOptions& options,
                                       std::optional<Vec3> up) noexcept {
  std::uint64_t generation = 0;
  {
    std::lock_guard lock(mutex_);
    queued_ = calibrator;  // within the capacity reserved at construction
    options_ = options;
    up_ = up;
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

void CalibrationWorker::store(const Calibration& c,
                              std::span<const std::optional<Vec3>> gravity) noexcept {
  {
    std::lock_guard lock(mutex_);
    toStore_ = c;
    gravity_.fill(std::nullopt);
    std::copy_n(gravity.begin(), std::min(gravity.size(), gravity_.size()), gravity_.begin());
  }
  cv_.notify_all();
}

void CalibrationWorker::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait(lock, [&] { return quit_ || solved_ < asked_ || toStore_; });
    if (quit_) return;
    if (toStore_) {
      const Calibration c = *toStore_;
      const GravityAtCalibration g = gravity_;
      toStore_.reset();
      lock.unlock();
      if (store_) store_(c, g);
      lock.lock();
      continue;
    }
    const std::uint64_t generation = asked_;
    working_ = queued_;
    const CalibrationOptions options = options_;
    const std::optional<Vec3> up = up_;
    lock.unlock();
    Result<Calibration> r = working_.solve(options, up);
    lock.lock();
    result_ = std::move(r);
    solved_ = generation;
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto w = write(eventFd_, &one, sizeof one);
  }
}

bool CalibrationWorker::takeResult(const Result<Calibration>*& out) noexcept {
  std::uint64_t n = 0;
  [[maybe_unused]] const auto r = read(eventFd_, &n, sizeof n);
  std::lock_guard lock(mutex_);
  // Only the latest solve counts; a superseded or cancelled one is dropped.
  if (solved_ != asked_ || taken_ == solved_ || cancelled_ == solved_) return false;
  taken_ = solved_;
  out = &*result_;
  return true;
}

}  // namespace tandem::loop
