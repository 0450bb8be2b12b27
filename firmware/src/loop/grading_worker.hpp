#pragma once
// The grading stage's long steps off the frame loop (SPEC §11: no step of the loop may take a
// frame period): closing a session (GradingStage::finish, a replay of the session, O(N W): 0.66 s
// for a 3-minute routine at full width, seconds for a 10-minute take) and selecting a routine
// (the grader's hold search, about 20 ms for 5,400 expert frames). A one-job handoff: the loop
// hands the stage over with finish() or select(), keeps its hands off it until the worker's
// eventfd says the job is done, and takes it back with takeDone(). Each job carries a generation,
// so a result is always the one of the job handed over last.
// \context finish(), select(), fd(), busy(), takeDone() from the loop thread; the job on the
// worker's thread.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "loop/grading_stage.hpp"
#include "loop/loop_settings.hpp"

namespace tandem::loop {

// A session's other closing work, done by the same worker right after the grader's replay: the
// repetition count's search of the person's own motion (RepetitionStage; tens of milliseconds
// for a 3-minute session, SPEC §11). closing() runs on the loop when the session ends, before
// the job is handed over; closeOffLoop() on the worker's thread; once the loop took the Finish
// job back (takeDone()), closed() fills the outcome in, on the loop, before it is stored.
class SessionCloser {
 public:
  virtual void closing() noexcept = 0;
  virtual void closeOffLoop() noexcept = 0;
  virtual void closed(SessionOutcome& outcome) noexcept = 0;

 protected:
  ~SessionCloser() = default;
};

class GradingWorker {
 public:
  enum class Job : std::uint8_t { None, Finish, Select };

  // closer: also closed by each Finish job (none: the grader alone).
  explicit GradingWorker(GradingStage& stage, SessionCloser* closer = nullptr);
  ~GradingWorker();
  GradingWorker(const GradingWorker&) = delete;
  GradingWorker& operator=(const GradingWorker&) = delete;

  // Hand the stage over; false (nothing handed) while a job is in flight.
  bool finish() noexcept;
  bool select(std::size_t routine) noexcept;
  int fd() const noexcept { return eventFd_; }
  // From a hand-over until takeDone() returned its job: the stage is the worker's.
  bool busy() const noexcept { return inFlight_ != Job::None; }
  // After fd() was readable: the job now done (the stage is the loop's again), or None.
  Job takeDone() noexcept;

 private:
  bool handOver(Job job, std::size_t routine) noexcept;
  void run();

  GradingStage& stage_;
  SessionCloser* closer_ = nullptr;
  int eventFd_ = -1;
  std::mutex mutex_;
  std::condition_variable cv_;
  Job job_ = Job::None;  // waiting for the worker (under mutex_)
  std::size_t routine_ = 0;
  std::uint64_t handed_ = 0;  // generation of the last job handed over (under mutex_)
  std::uint64_t done_ = 0;    // generation of the last job done (under mutex_)
  bool quit_ = false;
  Job inFlight_ = Job::None;  // the loop's view
  std::uint64_t inFlightGeneration_ = 0;
  std::thread thread_;
};

}  // namespace tandem::loop
