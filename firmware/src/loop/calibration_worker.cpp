#include "loop/calibration_worker.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

namespace tandem::loop {

CalibrationWorker::CalibrationWorker(std::function<void(const Calibration&)> store)
    : store_(std::move(store)), eventFd_(eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {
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

void CalibrationWorker::solve(const Calibrator& calibrator, const CalibrationOptions& options,
                              std::optional<Vec3> up) noexcept {
  {
    std::lock_guard lock(mutex_);
    job_ = &calibrator;
    options_ = options;
    up_ = up;
    busy_.store(true);
    done_.store(false);
    cancelled_.store(false);
  }
  cv_.notify_all();
}

void CalibrationWorker::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait(lock, [&] { return quit_ || job_ != nullptr; });
    if (quit_) return;
    const Calibrator* job = job_;
    const CalibrationOptions options = options_;
    const std::optional<Vec3> up = up_;
    job_ = nullptr;
    lock.unlock();
    Result<Calibration> r = job->solve(options, up);
    if (r && store_ && !cancelled_.load()) store_(*r);
    lock.lock();
    result_ = std::move(r);
    done_.store(true);
    busy_.store(false);
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto w = write(eventFd_, &one, sizeof one);
  }
}

bool CalibrationWorker::takeResult(const Result<Calibration>*& out) noexcept {
  std::uint64_t n = 0;
  [[maybe_unused]] const auto r = read(eventFd_, &n, sizeof n);
  if (!done_.exchange(false)) return false;
  if (cancelled_.load()) return false;
  out = &*result_;
  return true;
}

}  // namespace tandem::loop
