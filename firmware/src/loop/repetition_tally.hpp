#pragma once
// The live repetition count's tally, off the loop (SPEC §8, §11; core/repetitions.hpp): once a
// kLiveTallyFrames of a session, the count the session would end with were it to end then
// (reconciledCount() over the person's own motion so far: tens of milliseconds for a 3-minute
// session, too long for a frame), so that the count shown catches up with the person's own
// repetitions as soon as they are sure, rather than at the session's end.
// A one-job handoff on its own thread: the loop keeps the poses since the last tally and, when
// the worker is idle, swaps them for its empty inbox under the lock (no copy of the session);
// the worker appends them to its own copy of the session's motion, tallies it and leaves the
// count for the loop to take. Each job carries its session, so a tally of a session ended or
// abandoned is dropped, and a new session's first job starts the worker's copy afresh.
// \context configure() before any session (allocates); begin(), push(), offer(), take(), end()
// from the loop thread (no allocation, never wait: the lock is only tried); the tally on the
// worker's thread.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/own_repetitions.hpp"
#include "core/repetitions.hpp"

namespace tandem::loop {

class RepetitionTally {
 public:
  RepetitionTally();
  ~RepetitionTally();
  RepetitionTally(const RepetitionTally&) = delete;
  RepetitionTally& operator=(const RepetitionTally&) = delete;

  // Room for a session of up to maxFrames poses (a longer one is tallied no further).
  void configure(std::size_t maxFrames);
  // A session starts: what was pending or tallied before is not its.
  void begin() noexcept;
  // The session's frame, as the counter's own motion reads it (RepetitionCounter::ownPose()).
  void push(const JointDirections& pose) noexcept;
  // Hands the poses pending over for a tally against `model` with the expert's count so far;
  // false (they stay pending) while the last job is in flight.
  bool offer(const RepetitionModel& model, std::size_t expertCount) noexcept;
  // The count of this session's newest tally done since the last call, if any.
  std::optional<std::size_t> take() noexcept;
  // The session is over: a tally in flight is dropped.
  void end() noexcept;

 private:
  void run();

  // The loop's.
  std::vector<JointDirections> pending_;
  std::uint64_t session_ = 0;
  bool overflow_ = false;  // pending_ was full: this session is tallied no further

  std::mutex mutex_;
  std::condition_variable cv_;
  // Under mutex_.
  std::vector<JointDirections> inbox_;  // handed over, emptied by the worker
  const RepetitionModel* model_ = nullptr;
  std::size_t expertCount_ = 0;
  std::uint64_t jobSession_ = 0;
  bool job_ = false, inFlight_ = false, quit_ = false;
  std::optional<std::size_t> result_;
  std::uint64_t resultSession_ = 0;

  // The worker's.
  OwnMotion own_;
  std::uint64_t ownSession_ = 0;
  std::thread thread_;
};

}  // namespace tandem::loop
