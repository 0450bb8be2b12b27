#pragma once
// Calibration's solve off the frame loop (SPEC §5; core/calibration.hpp: the solve allocates and
// takes milliseconds of RANSAC and SVD). Each solve has its own generation, its own copy of the
// frames and the identities of the sensors they came from (serial, port and gravity, as they
// were when the solve was asked): solve() copies the loop's Calibrator and those identities into
// the worker's slot (the loop may clear and refill its own at once) and returns the generation;
// a result is handed back only for the latest solve, and only if that one was not cancelled (a
// sensor lost while solving, a press). Nothing is stored by the worker on its own: the loop
// installs a result, then asks for that generation to be stored (store(), a file write, on the
// worker), under the identities its solve was asked with, never those of another solve; a store
// asked for is made before the worker stops.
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
#include "core/calibration_file.hpp"

namespace tandem::loop {

// One identity per sensor slot, each string reserved for kIdentityChars so that handing them
// over allocates nothing (a Kinect's serial is 16 characters, a USB port path a dozen or so).
inline constexpr std::size_t kIdentityChars = 64;
using SensorIdentities = std::array<SensorIdentity, kMaxSensors>;
void reserveIdentities(SensorIdentities& ids);

class CalibrationWorker {
 public:
  // The calibration and the sensors it was made for, main sensor first.
  using Store = std::function<void(const Calibration&, std::span<const SensorIdentity>)>;

  // store: called on the worker for each calibration the loop installed (may be empty).
  CalibrationWorker(std::size_t sensors, std::size_t maxFrames, Store store = {});
  ~CalibrationWorker();
  CalibrationWorker(const CalibrationWorker&) = delete;
  CalibrationWorker& operator=(const CalibrationWorker&) = delete;

  // Solves a copy of the calibrator's frames, made by these sensors (one identity each, as they
  // are now); supersedes a solve in flight. Its generation.
  std::uint64_t solve(const Calibrator& calibrator, const CalibrationOptions& options,
                      std::optional<Vec3> up, std::span<const SensorIdentity> sensors) noexcept;
  // Forgets the latest solve (its result is dropped when it arrives, and never stored).
  void cancel() noexcept;
  int fd() const noexcept { return eventFd_; }
  bool busy() const noexcept;

  struct Solved {
    std::uint64_t generation = 0;
    const Result<Calibration>* result = nullptr;
    std::span<const SensorIdentity> sensors;  // as they were when the solve was asked
  };
  // After fd() was readable: the latest solve's result, not cancelled (the loop copies what it
  // needs before its next solve()). False when there is none.
  bool takeResult(Solved& out) noexcept;
  // Stores an installed calibration on the worker (the store hook), under the identities that
  // generation's solve was asked with. False (nothing stored) when that generation is not the
  // latest taken: a stale solve never stores.
  bool store(std::uint64_t generation, const Calibration& c) noexcept;

 private:
  void run();

  Store store_;
  std::size_t sensors_;
  int eventFd_ = -1;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  // Under mutex_: the job handed over, the generations asked, solved, cancelled and taken, the
  // calibration to store and its sensors.
  Calibrator queued_;
  CalibrationOptions options_;
  std::optional<Vec3> up_;
  SensorIdentities queuedSensors_;
  std::uint64_t asked_ = 0, solved_ = 0, cancelled_ = 0, taken_ = 0;
  std::optional<Calibration> toStore_;
  SensorIdentities storeSensors_;
  bool quit_ = false;
  Calibrator working_;                        // the worker's own copy while it solves
  SensorIdentities workingSensors_;           // and the sensors it came from
  std::optional<Result<Calibration>> result_;  // of generation solved_ (written under mutex_)
  SensorIdentities resultSensors_;             // likewise
  std::thread thread_;
};

}  // namespace tandem::loop
