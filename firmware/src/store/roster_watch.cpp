#include "store/roster_watch.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>

#include "io/atomic_file.hpp"
#include "store/profile_roster.hpp"

namespace tandem::store {

std::size_t RosterSnapshot::indexOf(std::int64_t id) const noexcept {
  for (std::size_t i = 0; i < count; ++i)
    if (profiles[i].id == id) return i;
  return 0;
}

std::int64_t readLastProfile(const std::string& stateDir) noexcept {
  if (stateDir.empty()) return kGuestProfileId;
  try {
    auto text = io::readWholeFile(stateDir + "/" + std::string(kLastProfileFile), 32);
    if (!text) return kGuestProfileId;
    std::int64_t id = 0;
    const char* end = text->data() + text->size();
    while (end > text->data() && (end[-1] == '\n' || end[-1] == ' ')) --end;
    const auto [p, ec] = std::from_chars(text->data(), end, id);
    return ec == std::errc() && p == end && id > 0 ? id : kGuestProfileId;
  } catch (...) {
    return kGuestProfileId;
  }
}

Result<std::unique_ptr<RosterWatch>> RosterWatch::start(const std::string& dbPath,
                                                        const std::string& stateDir,
                                                        std::int64_t pollMs) {
  auto db = SessionDb::open(dbPath, SessionDb::Mode::ReadOnly);
  if (!db) return std::unexpected(db.error());
  std::unique_ptr<RosterWatch> w(
      new RosterWatch(std::move(*db), stateDir, std::max<std::int64_t>(pollMs, 10)));
  w->kept_ = readLastProfile(stateDir);
  w->picked_.store(w->kept_);
  w->load();
  if (w->version() == 0) return fail(ErrorCode::Io, dbPath + ": the profiles cannot be read");
  w->thread_ = std::thread([p = w.get()] { p->run(); });
  return w;
}

RosterWatch::RosterWatch(SessionDb db, std::string stateDir, std::int64_t pollMs)
    : db_(std::move(db)), stateDir_(std::move(stateDir)), pollMs_(pollMs) {}

RosterWatch::~RosterWatch() {
  {
    std::lock_guard l(wakeLock_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool RosterWatch::latest(RosterSnapshot& out, std::uint64_t haveVersion) const noexcept {
  if (version() == haveVersion) return false;
  std::unique_lock l(lock_, std::try_to_lock);
  if (!l.owns_lock() || snap_.version == haveVersion) return false;
  out = snap_;
  return true;
}

void RosterWatch::remember(std::int64_t profileId) noexcept {
  picked_.store(profileId, std::memory_order_relaxed);
}

void RosterWatch::reloadNow() {
  std::unique_lock l(wakeLock_);
  const std::uint64_t ticket = ++reloadsAsked_;
  wake_.notify_all();
  wake_.wait(l, [&] { return reloadsDone_ >= ticket || stop_; });
}

void RosterWatch::load() {
  auto dv = db_.dataVersion();
  if (!dv) {
    std::fprintf(stderr, "tandem: profiles not reloaded: %s\n", dv.error().message.c_str());
    return;
  }
  if (*dv == dataVersion_) return;
  auto roster = ProfileRoster::load(db_);
  if (!roster) {
    std::fprintf(stderr, "tandem: profiles not reloaded: %s\n", roster.error().message.c_str());
    return;
  }
  dataVersion_ = *dv;
  RosterSnapshot next;
  const auto all = roster->all();
  next.count = std::min(all.size(), kRosterMax);
  if (all.size() > kRosterMax) {
    std::fprintf(stderr, "tandem: %zu profiles; the idle screen offers the first %zu\n", all.size(),
                 kRosterMax);
  }
  for (std::size_t i = 0; i < next.count; ++i) {
    next.profiles[i].id = all[i].id;
    (void)SessionRecord::setText(next.profiles[i].name, all[i].name);
  }
  next.lastPicked = kept_;
  std::lock_guard l(lock_);
  next.version = snap_.version + 1;
  snap_ = next;
  version_.store(next.version, std::memory_order_release);
}

// Keeps the pick in <state>/last-profile (temporary file, fsync, rename: a power cut leaves the
// old pick or the new one).
void RosterWatch::keepPick() {
  const std::int64_t picked = picked_.load(std::memory_order_relaxed);
  if (picked == kept_ || stateDir_.empty()) return;
  auto dir = io::DirFd::open(stateDir_);
  if (dir) {
    if (auto ok = io::writeFileAtomically(*dir, std::string(kLastProfileFile),
                                          std::to_string(picked) + "\n");
        !ok) {
      std::fprintf(stderr, "tandem: last profile not kept: %s\n", ok.error().message.c_str());
    }
  }
  kept_ = picked;  // one attempt per pick: a failing disk is not hammered each second
}

void RosterWatch::run() {
  std::unique_lock l(wakeLock_);
  while (!stop_) {
    const std::uint64_t asked = reloadsAsked_;
    l.unlock();
    try {
      load();
      keepPick();
    } catch (const std::exception& e) {  // out of memory: try again at the next poll
      std::fprintf(stderr, "tandem: profiles not reloaded: %s\n", e.what());
    }
    l.lock();
    reloadsDone_ = asked;
    wake_.notify_all();
    wake_.wait_for(l, std::chrono::milliseconds(pollMs_),
                   [&] { return stop_ || reloadsAsked_ != reloadsDone_; });
  }
}

}  // namespace tandem::store
