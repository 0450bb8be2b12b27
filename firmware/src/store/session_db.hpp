#pragma once
// The session database (SPEC §8): profiles and every finished session, in SQLite on the data
// partition (<state>/sessions.db).
//
// Durability: WAL with synchronous=FULL. In WAL mode NORMAL skips the fsync at each commit and so
// may lose the last committed sessions at a power cut (the database stays consistent); FULL syncs
// the WAL at every commit, so a session whose commit returned survives the cut. A session is one
// small transaction at the end of a session, so the cost (one fsync, a few ms on an SD card) is
// paid off the frame loop, by the writer thread.
//
// Schema: versioned by PRAGMA user_version, upgraded by the migrations in session_db.cpp, each in
// its own transaction with the version bump. A database from a newer firmware is refused, not
// touched.
//
// \context One SessionDb per thread; SQLite's own locking (busy timeout) serialises writers
// across processes (the kiosk, `tandem users`, `tandem export`).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "store/session_record.hpp"

struct sqlite3;
struct sqlite3_stmt;

namespace tandem::store {

inline constexpr std::int64_t kGuestProfileId = 1;
inline constexpr std::string_view kGuestProfileName = "Guest";
inline constexpr std::size_t kProfileNameMax = 40;  // bytes; fits the idle screen at 3 m
inline constexpr int kSchemaVersion = 4;
// Read-only opens read schemas back to this one as they are (`tandem export` of a database the
// kiosk has not upgraded yet): what an older schema lacks reads as unknown.
inline constexpr int kOldestReadableSchema = 1;

struct Profile {
  std::int64_t id = 0;
  std::string name;
};

struct StoredSession {
  std::int64_t id = 0;
  SessionRecord record;
};

// A profile name a person can read from 3 m and type again: 1..40 bytes, printable, no leading or
// trailing space, no control characters. The error says which rule.
Result<void> checkProfileName(std::string_view name);

class SessionDb {
 public:
  enum class Mode { ReadWrite, ReadOnly };
  // Opens (creating and migrating in ReadWrite mode) the database at path.
  static Result<SessionDb> open(const std::string& path, Mode mode = Mode::ReadWrite);

  SessionDb(SessionDb&&) noexcept;
  SessionDb& operator=(SessionDb&&) noexcept;
  ~SessionDb();

  int schemaVersion() const;
  // This connection's PRAGMA synchronous (0 OFF, 1 NORMAL, 2 FULL, 3 EXTRA); -1 on error.
  int synchronousLevel();
  // "ok" when SQLite's PRAGMA integrity_check finds nothing wrong, else its first findings.
  Result<std::string> integrityCheck();

  // PRAGMA data_version: changes when another connection committed since this one last looked.
  Result<std::int64_t> dataVersion();

  Result<std::vector<Profile>> profiles();  // the guest first, then by name
  Result<Profile> addProfile(std::string_view name);
  Result<void> renameProfile(std::string_view oldName, std::string_view newName);

  // One transaction; when it returns a value the session is on disk (synchronous=FULL).
  Result<std::int64_t> insertSession(const SessionRecord& s);
  // Sessions oldest first; all of them when profile/routine are not given. Every row is decoded
  // and validated (decodeSessionRow): a bad row is an error naming it, never a silent value.
  Result<std::vector<StoredSession>> sessions(std::optional<std::int64_t> profileId = {},
                                              std::optional<std::string_view> routineId = {});

 private:
  SessionDb() = default;
  Result<void> exec(const char* sql);
  Result<void> migrate();
  Error sqlError(std::string_view what) const;

  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_ = nullptr;  // prepared once: the writer inserts without re-parsing
  int version_ = 0;
};

// Where the database lives under a state directory.
std::string sessionDbPath(std::string_view stateDir);

}  // namespace tandem::store
