#include "loop/grading_worker.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

namespace tandem::loop {

GradingWorker::GradingWorker(GradingStage& stage, SessionCloser* closer)
    : stage_(stage), closer_(closer), eventFd_(eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {
  thread_ = std::thread([this] { run(); });
}

GradingWorker::~GradingWorker() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
  if (eventFd_ >= 0) close(eventFd_);
}

bool GradingWorker::finish() noexcept {
  return handOver(Job::Finish, 0);
}

bool GradingWorker::select(std::size_t routine) noexcept {
  return handOver(Job::Select, routine);
}

bool GradingWorker::handOver(Job job, std::size_t routine) noexcept {
  if (busy()) return false;
  {
    std::lock_guard lock(mutex_);
    job_ = job;
    routine_ = routine;
    inFlightGeneration_ = ++handed_;
  }
  inFlight_ = job;
  cv_.notify_all();
  return true;
}

void GradingWorker::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait(lock, [&] { return quit_ || job_ != Job::None; });
    if (quit_) return;
    const Job job = job_;
    const std::size_t routine = routine_;
    const std::uint64_t generation = handed_;
    job_ = Job::None;
    lock.unlock();
    // The stage is the worker's until the loop took this job back (busy()).
    if (job == Job::Finish) {
      stage_.finish();
      if (closer_ != nullptr) closer_->closeOffLoop();
    }
    if (job == Job::Select) stage_.select(routine);
    lock.lock();
    done_ = generation;
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto w = write(eventFd_, &one, sizeof one);
  }
}

GradingWorker::Job GradingWorker::takeDone() noexcept {
  std::uint64_t n = 0;
  [[maybe_unused]] const auto r = read(eventFd_, &n, sizeof n);
  if (inFlight_ == Job::None) return Job::None;
  {
    std::lock_guard lock(mutex_);
    if (done_ != inFlightGeneration_) return Job::None;
  }
  const Job job = inFlight_;
  inFlight_ = Job::None;
  return job;
}

}  // namespace tandem::loop
