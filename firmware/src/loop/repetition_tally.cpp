#include "loop/repetition_tally.hpp"

#include <utility>

namespace tandem::loop {

RepetitionTally::RepetitionTally() : thread_([this] { run(); }) {}

RepetitionTally::~RepetitionTally() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void RepetitionTally::configure(std::size_t maxFrames) {
  std::lock_guard lock(mutex_);
  pending_.clear();
  pending_.reserve(maxFrames);
  inbox_.clear();
  inbox_.reserve(maxFrames);
  own_.configure(maxFrames);  // the worker is idle: no job before a session begins
  ownSession_ = 0;
}

void RepetitionTally::begin() noexcept {
  ++session_;
  pending_.clear();
  overflow_ = false;
}

void RepetitionTally::push(const JointDirections& pose) noexcept {
  if (pending_.size() < pending_.capacity())
    pending_.push_back(pose);
  else
    overflow_ = true;
}

bool RepetitionTally::offer(const RepetitionModel& model, std::size_t expertCount) noexcept {
  if (overflow_) return false;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || job_ || inFlight_) return false;
  pending_.swap(inbox_);  // the inbox is empty: pending_ now is, with its room
  model_ = &model;
  expertCount_ = expertCount;
  jobSession_ = session_;
  job_ = true;
  lock.unlock();
  cv_.notify_all();
  return true;
}

std::optional<std::size_t> RepetitionTally::take() noexcept {
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !result_ || resultSession_ != session_) return std::nullopt;
  return std::exchange(result_, std::nullopt);
}

void RepetitionTally::end() noexcept {
  ++session_;
  pending_.clear();
}

void RepetitionTally::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait(lock, [&] { return quit_ || job_; });
    if (quit_) return;
    job_ = false;
    inFlight_ = true;
    if (jobSession_ != ownSession_) {
      own_.reset();
      ownSession_ = jobSession_;
    }
    for (const JointDirections& pose : inbox_) own_.push(pose);
    inbox_.clear();
    const RepetitionModel& model = *model_;
    const std::size_t expertCount = expertCount_;
    lock.unlock();
    const std::size_t count =
        reconciledCount(model, expertCount, own_.repeats(true, model.shortestOwnPeriod()), true);
    lock.lock();
    inFlight_ = false;
    result_ = count;
    resultSession_ = ownSession_;
  }
}

}  // namespace tandem::loop
