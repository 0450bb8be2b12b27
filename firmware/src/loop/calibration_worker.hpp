#pragma once
// Calibration's solve off the frame loop (SPEC §5; core/calibration.hpp: the solve allocates and
// takes milliseconds of RANSAC and SVD). Each solve has its own generation and its own copy of
// the frames: solve() copies the loop's Calibrator into the worker's slot (the loop may clear and
// refill its own at once) and returns the generation; a result is handed back only for the
// latest solve, and only if that one was not cancelled (a sensor lost while solving, a press).
// Nothing is stored by the worker on its own: the loop installs a result, then asks for it to be
// stored (store(), a file write, on the worker).
// \context solve(), cancel(), store(), fd(), busy(), takeResult() from the loop thread; the solve
// and the store hook on the worker thread.

#include <array>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <span>
#include <thread>

#include "core/calibration.hpp"

namespace tandem::loop {

// Each sensor's gravity when the calibration was made (nullopt where unknown).
using GravityAtCalibration = std::array<std::optional<Vec3>, kMaxSensors>;

class CalibrationWorker {
 public:
  using Store = std::function<void(const Calibration&, std::span<const std::optional<Vec3>>)>;

  // store: called on the worker for each calibration the loop installed (may be empty).
  CalibrationWorker(std::size_t sensors, std::size_t maxFrames, Store store = {});
  ~CalibrationWorker();
  CalibrationWorker(const CalibrationWorker&) = delete;
  CalibrationWorker& operator=(const CalibrationWorker&) = delete;

  // Solves a copy of the calibrator's frames; supersedes a solve in flight. Its generation.
  std::uint64_t solve(const Calibrator& calibrator, const CalibrationOptions& options,
                      std::optional<Vec3> up) noexcept;
  // Forgets the latest solve (its result is dropped when it arrives).
  void cancel() noexcept;
  int fd() const noexcept { return eventFd_; }
  bool busy() const noexcept;
  // After fd() was readable: the latest solve's result, not cancelled (the loop copies what it
  // needs before its next solve()). False when there is none.
  bool takeResult(const Result<Calibration>*& out) noexcept;
  // Stores an installed calibration on the worker (the store hook), with the sensors' gravity.
  void store(const Calibration& c, std::span<const std::optional<Vec3>> gravity) noexcept;

 private:
  void run();

  Store store_;
  int eventFd_ = -1;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  // Under mutex_: the frames handed over, the generations asked, solved and cancelled.
  Calibrator queued_;
  CalibrationOptions options_;
  std::optional<Vec3> up_;
  std::uint64_t asked_ = 0, solved_ = 0, cancelled_ = 0, taken_ = 0;
  std::optional<Calibration> toStore_;
  GravityAtCalibration gravity_{};
  bool quit_ = false;
  Calibrator working_;                        // the worker's own copy while it solves
  std::optional<Result<Calibration>> result_;  // of generation solved_ (written under mutex_)
  std::thread thread_;
};

}  // namespace tandem::loop
