#include "store/session_writer.hpp"

#include <algorithm>
#include <cstdio>

namespace tandem::store {

Result<std::unique_ptr<SessionWriter>> SessionWriter::start(const std::string& dbPath,
                                                            std::size_t capacity,
                                                            OnCommit onCommit) {
  if (capacity == 0 || capacity > (1u << 20)) {
    return fail(ErrorCode::InvalidArgument, "session queue capacity out of range");
  }
  auto db = SessionDb::open(dbPath);
  if (!db) return std::unexpected(db.error());
  std::unique_ptr<SessionWriter> w(
      new SessionWriter(std::move(*db), capacity, std::move(onCommit)));
  w->thread_ = std::thread([p = w.get()] { p->run(); });
  return w;
}

SessionWriter::SessionWriter(SessionDb db, std::size_t capacity, OnCommit onCommit)
    : db_(std::move(db)), slots_(capacity), onCommit_(std::move(onCommit)) {}

SessionWriter::~SessionWriter() {
  stop_.store(true);
  wake_.fetch_add(1);
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

bool SessionWriter::submit(const SessionRecord& s) noexcept {
  const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
  const std::uint32_t head = head_.load(std::memory_order_acquire);
  if (tail - head >= slots_.size()) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  slots_[tail % slots_.size()] = s;
  tail_.store(tail + 1, std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_one();
  return true;
}

void SessionWriter::drain() {
  const std::uint32_t target = tail_.load(std::memory_order_acquire);
  for (std::uint32_t d = done_.load(); static_cast<std::int32_t>(target - d) > 0;
       d = done_.load()) {
    done_.wait(d);
  }
}

bool SessionWriter::latestProgress(ProgressSnapshot& out) const noexcept {
  std::unique_lock lock(progressLock_, std::try_to_lock);
  if (!lock.owns_lock() || progress_.commits == 0) return false;
  out = progress_;
  return true;
}

void SessionWriter::publishProgress(const SessionRecord& s, std::uint64_t commits) {
  auto p = progressFor(db_, s.profileId, s.routine());
  if (!p) {
    std::fprintf(stderr, "tandem: progress not computed: %s\n", p.error().message.c_str());
    return;
  }
  ProgressSnapshot snap;
  snap.commits = commits;
  snap.profileId = s.profileId;
  snap.routineId = s.routineId;
  snap.count = std::min(p->costHistory.size(), snap.history.size());
  std::copy_n(p->costHistory.end() - static_cast<std::ptrdiff_t>(snap.count), snap.count,
              snap.history.begin());
  snap.slope = p->slope;
  snap.intercept = p->intercept;
  snap.verdict = p->verdict;
  std::lock_guard lock(progressLock_);
  progress_ = snap;
}

void SessionWriter::run() {
  for (;;) {
    const std::uint32_t wake = wake_.load(std::memory_order_acquire);
    std::uint32_t head = head_.load(std::memory_order_relaxed);
    const std::uint32_t tail = tail_.load(std::memory_order_acquire);
    if (head == tail) {
      if (stop_.load()) return;
      wake_.wait(wake);
      continue;
    }
    const SessionRecord s = slots_[head % slots_.size()];
    head_.store(head + 1, std::memory_order_release);
    if (auto id = db_.insertSession(s)) {
      const std::uint64_t n = committed_.fetch_add(1) + 1;
      if (onCommit_) onCommit_(*id, s);
      publishProgress(s, n);
    } else {
      failed_.fetch_add(1);
      std::fprintf(stderr, "tandem: session not stored: %s\n", id.error().message.c_str());
    }
    done_.fetch_add(1, std::memory_order_release);
    done_.notify_all();
  }
}

}  // namespace tandem::store
