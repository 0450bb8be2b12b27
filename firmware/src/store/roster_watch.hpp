#pragma once
// The profiles for the idle screen (SPEC §10), kept current off the frame loop: a thread loads
// the roster at start and again whenever the database changed (a technician ran `tandem users
// add` or `rename` while the kiosk runs), and publishes it in fixed storage that the loop copies
// without allocating. It also keeps the profile last picked on the idle screen in the state
// folder, so that a box with only a start button (a resident's) still trains its resident after
// a restart.
//
// Change detection: PRAGMA data_version, which changes when another connection committed; read
// once a second (a microsecond query; a name typed by a technician shows within that second).
//
// \context latest(), version() and remember(): the frame loop (never block, never allocate).
// start() and the destructor: the owning thread.

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "core/result.hpp"
#include "store/session_db.hpp"

namespace tandem::store {

// Next steps through the profiles one press at a time: more than this many are not offered on
// the idle screen (the guest and the first by name are; the journal says how many were left out).
inline constexpr std::size_t kRosterMax = 64;

struct RosterEntry {
  std::int64_t id = 0;
  std::array<char, kProfileNameMax + 1> name{};  // NUL-terminated
  std::string_view view() const noexcept {
    return {name.data(), std::char_traits<char>::length(name.data())};
  }
};

struct RosterSnapshot {
  std::uint64_t version = 0;  // bumped by each load (0: nothing loaded yet)
  std::size_t count = 0;      // the guest first, then by name
  std::array<RosterEntry, kRosterMax> profiles{};
  std::int64_t lastPicked = kGuestProfileId;  // as remembered in the state folder at start
  // The index of a profile by id; 0 (the guest) when it is not there.
  std::size_t indexOf(std::int64_t id) const noexcept;
};

class RosterWatch {
 public:
  // Opens the database (it must exist: the session writer creates it) and loads the roster once
  // before returning. stateDir: where the last pick is kept ("" : not kept).
  static Result<std::unique_ptr<RosterWatch>> start(const std::string& dbPath,
                                                    const std::string& stateDir,
                                                    std::int64_t pollMs = 1000);
  ~RosterWatch();
  RosterWatch(const RosterWatch&) = delete;
  RosterWatch& operator=(const RosterWatch&) = delete;

  std::uint64_t version() const noexcept { return version_.load(std::memory_order_acquire); }
  // Copies the roster when it is newer than haveVersion; false when it is not, or while the
  // watcher is replacing it this instant (try again later).
  bool latest(RosterSnapshot& out, std::uint64_t haveVersion) const noexcept;
  // The profile picked on the idle screen; written to the state folder by the watcher's thread.
  void remember(std::int64_t profileId) noexcept;
  // Reloads now and waits for it (tests, and whoever just changed the profiles in-process).
  void reloadNow();

 private:
  RosterWatch(SessionDb db, std::string stateDir, std::int64_t pollMs);
  void run();
  void load();
  void keepPick();

  SessionDb db_;
  std::string stateDir_;
  std::int64_t pollMs_;
  std::int64_t dataVersion_ = -1;
  mutable std::mutex lock_;  // the loop only try_locks it
  RosterSnapshot snap_;
  std::atomic<std::uint64_t> version_{0};
  std::atomic<std::int64_t> picked_{kGuestProfileId};
  std::int64_t kept_ = kGuestProfileId;
  std::mutex wakeLock_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::uint64_t reloadsAsked_ = 0, reloadsDone_ = 0;
  std::thread thread_;
};

// Where the last pick is kept under a state directory, and reading it back (the guest when
// missing or unreadable: a damaged file must not stop the kiosk).
inline constexpr std::string_view kLastProfileFile = "last-profile";
std::int64_t readLastProfile(const std::string& stateDir) noexcept;

}  // namespace tandem::store
