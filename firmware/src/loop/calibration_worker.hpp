#pragma once
// Calibration's solve off the frame loop (SPEC §5; core/calibration.hpp: the solve allocates and
// takes milliseconds of RANSAC and SVD). The loop collects frames into the Calibrator, hands it
// over with solve(), keeps its hands off it until the worker's eventfd says the result is there,
// then takes the result. Storing the calibration (a file write) runs on the worker too.
// \context solve(), fd(), takeResult() from the loop thread; the solve and the store hook on the
// worker thread.

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "core/calibration.hpp"

namespace tandem::loop {

class CalibrationWorker {
 public:
  // store: called on the worker with each successful calibration (may be empty).
  explicit CalibrationWorker(std::function<void(const Calibration&)> store = {});
  ~CalibrationWorker();
  CalibrationWorker(const CalibrationWorker&) = delete;
  CalibrationWorker& operator=(const CalibrationWorker&) = delete;

  // Starts solving; the calibrator must not be touched until the result was taken.
  void solve(const Calibrator& calibrator, const CalibrationOptions& options,
             std::optional<Vec3> up) noexcept;
  int fd() const noexcept { return eventFd_; }
  bool busy() const noexcept { return busy_.load(); }
  // After fd() was readable: the result (the loop copies what it needs). False when none.
  bool takeResult(const Result<Calibration>*& out) noexcept;
  // Forget a solve in flight (its result is dropped when it arrives).
  void cancel() noexcept { cancelled_.store(true); }

 private:
  void run();

  std::function<void(const Calibration&)> store_;
  int eventFd_ = -1;
  std::mutex mutex_;
  std::condition_variable cv_;
  const Calibrator* job_ = nullptr;
  CalibrationOptions options_;
  std::optional<Vec3> up_;
  bool quit_ = false;
  std::atomic<bool> busy_{false};
  std::atomic<bool> done_{false};
  std::atomic<bool> cancelled_{false};
  std::optional<Result<Calibration>> result_;
  std::thread thread_;
};

}  // namespace tandem::loop
