#pragma once
// Writes finished sessions to the database off the frame loop (DESIGN.md "Threads"): the loop
// hands a fixed-size SessionRecord to a bounded single-producer queue, a writer thread commits it.
// submit() never allocates, never takes a lock and never waits for the disk; a full queue drops
// the record and counts it (at one session a minute and a few ms a commit, it does not fill).
//
// \context submit(): the frame loop only (one producer). Everything else: the owning thread.

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/result.hpp"
#include "store/progress.hpp"
#include "store/session_db.hpp"

namespace tandem::store {

// The progress of the profile and routine of the last committed session, computed by the writer
// thread from the stored history after the commit, in fixed storage for the loop to copy.
struct ProgressSnapshot {
  std::uint64_t commits = 0;  // the writer's commit count it belongs to (0: none yet)
  std::int64_t profileId = 0;
  std::array<char, kRoutineIdCapacity> routineId{};
  std::array<float, kTrendHistoryMax> history{};  // oldest first
  std::size_t count = 0;
  float slope = 0, intercept = 0;
  TrendVerdict verdict = TrendVerdict::NotEnoughData;
};

class SessionWriter {
 public:
  // Called on the writer thread after each commit returned (the session is on disk).
  using OnCommit = std::function<void(std::int64_t rowId, const SessionRecord&)>;

  // Opens the database (creating and migrating it) and starts the writer thread. capacity: the
  // queue's slots, allocated here once.
  static Result<std::unique_ptr<SessionWriter>> start(const std::string& dbPath,
                                                      std::size_t capacity = 16,
                                                      OnCommit onCommit = {});
  ~SessionWriter();  // commits what is queued, then stops the thread
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  // Queues a copy of s; false (and counted as dropped) when the queue is full.
  bool submit(const SessionRecord& s) noexcept;
  // Waits until every record submitted so far is committed or has failed.
  void drain();

  // Copies the latest progress snapshot; false when there is none yet or the writer is updating
  // it this instant (try again next frame). Never blocks, never allocates.
  bool latestProgress(ProgressSnapshot& out) const noexcept;

  std::uint64_t committed() const { return committed_.load(); }
  std::uint64_t failed() const { return failed_.load(); }
  std::uint64_t dropped() const { return dropped_.load(); }

 private:
  SessionWriter(SessionDb db, std::size_t capacity, OnCommit onCommit);
  void run();
  void publishProgress(const SessionRecord& s, std::uint64_t commits);

  SessionDb db_;
  std::vector<SessionRecord> slots_;
  OnCommit onCommit_;
  // Ring indices (wrapping 32-bit counters; 32-bit so that wait/notify are plain futexes).
  std::atomic<std::uint32_t> head_{0};  // next slot the writer takes
  std::atomic<std::uint32_t> tail_{0};  // next slot the loop fills
  std::atomic<std::uint32_t> wake_{0};  // bumped to wake the writer
  std::atomic<std::uint32_t> done_{0};  // records finished (committed or failed)
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> committed_{0}, failed_{0}, dropped_{0};
  mutable std::mutex progressLock_;  // the loop only try_locks it
  ProgressSnapshot progress_;
  std::thread thread_;
};

}  // namespace tandem::store
