#include "store/session_db.hpp"

#include <array>
#include <chrono>
#include <filesystem>
#include <utility>

#include <sqlite3.h>

#include "io/atomic_file.hpp"
#include "store/session_row.hpp"

namespace tandem::store {
namespace {

// Migration k takes user_version k to k + 1. Append only; never edit a shipped one.
constexpr std::array<const char*, kSchemaVersion> kMigrations = {
    // 0 -> 1: profiles (the guest always exists) and sessions.
    "CREATE TABLE profiles("
    "  id INTEGER PRIMARY KEY,"
    "  name TEXT NOT NULL UNIQUE COLLATE NOCASE,"
    "  created_ms INTEGER NOT NULL);"
    "INSERT INTO profiles(id, name, created_ms) VALUES(1, 'Guest', 0);"
    "CREATE TABLE sessions("
    "  id INTEGER PRIMARY KEY,"
    "  profile_id INTEGER NOT NULL REFERENCES profiles(id),"
    "  routine_id TEXT NOT NULL,"
    "  routine_hash TEXT NOT NULL,"
    "  start_ms INTEGER NOT NULL,"
    "  feedback INTEGER NOT NULL,"
    "  duration_s REAL NOT NULL,"
    "  session_cost REAL NOT NULL,"
    "  joint_costs BLOB NOT NULL,"
    "  limb_scores BLOB NOT NULL);"
    "CREATE INDEX sessions_by_profile_routine ON sessions(profile_id, routine_id, start_ms);",
    // 1 -> 2: repetitions counted of the expert's, and per motion angle the mean range reached
    // and its target (float32 blobs, NaN where not worked); NULL in the sessions stored before.
    "ALTER TABLE sessions ADD COLUMN reps INTEGER;"
    "ALTER TABLE sessions ADD COLUMN reps_target INTEGER;"
    "ALTER TABLE sessions ADD COLUMN rom_reached BLOB;"
    "ALTER TABLE sessions ADD COLUMN rom_target BLOB;"
    "ALTER TABLE sessions ADD COLUMN rom_main INTEGER;",
    // 2 -> 3: the range reached per counted repetition and motion angle (float32 blob, a
    // repetition's angles after another, NaN where not worked); NULL in the sessions before.
    "ALTER TABLE sessions ADD COLUMN rom_per_repetition BLOB;",
    // 3 -> 4: the 0-100 score the result showed (it is measured above the floor of the session's
    // source, which the cost alone does not hold); NULL in the sessions stored before.
    "ALTER TABLE sessions ADD COLUMN score INTEGER;",
};

// Finalises a statement when it leaves scope.
struct Statement {
  sqlite3_stmt* s = nullptr;
  ~Statement() { sqlite3_finalize(s); }
};

std::string_view columnText(sqlite3_stmt* s, int col) {
  const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(s, col));
  return p ? std::string_view(p, static_cast<std::size_t>(sqlite3_column_bytes(s, col)))
           : std::string_view();
}

std::span<const std::byte> columnBlob(sqlite3_stmt* s, int col) {
  const void* p = sqlite3_column_blob(s, col);
  return p ? std::span(static_cast<const std::byte*>(p),
                       static_cast<std::size_t>(sqlite3_column_bytes(s, col)))
           : std::span<const std::byte>();
}

}  // namespace

std::string sessionDbPath(std::string_view stateDir) {
  return std::string(stateDir) + "/sessions.db";
}

Result<void> checkProfileName(std::string_view name) {
  if (name.empty()) return fail(ErrorCode::InvalidArgument, "a profile name cannot be empty");
  if (name.size() > kProfileNameMax) {
    return fail(ErrorCode::InvalidArgument,
                "a profile name has at most " + std::to_string(kProfileNameMax) + " bytes");
  }
  if (name.front() == ' ' || name.back() == ' ') {
    return fail(ErrorCode::InvalidArgument, "a profile name cannot start or end with a space");
  }
  for (char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      return fail(ErrorCode::InvalidArgument, "a profile name cannot hold control characters");
    }
  }
  return {};
}

SessionDb::SessionDb(SessionDb&& o) noexcept
    : db_(std::exchange(o.db_, nullptr)),
      insert_(std::exchange(o.insert_, nullptr)),
      version_(o.version_) {}

SessionDb& SessionDb::operator=(SessionDb&& o) noexcept {
  if (this != &o) {
    sqlite3_finalize(insert_);
    sqlite3_close_v2(db_);
    db_ = std::exchange(o.db_, nullptr);
    insert_ = std::exchange(o.insert_, nullptr);
    version_ = o.version_;
  }
  return *this;
}

SessionDb::~SessionDb() {
  sqlite3_finalize(insert_);
  sqlite3_close_v2(db_);
}

Error SessionDb::sqlError(std::string_view what) const {
  return Error{ErrorCode::Io,
               std::string(what) + ": " + (db_ ? sqlite3_errmsg(db_) : "no database")};
}

Result<void> SessionDb::exec(const char* sql) {
  char* msg = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &msg) != SQLITE_OK) {
    std::string m = msg ? msg : sqlite3_errmsg(db_);
    sqlite3_free(msg);
    return fail(ErrorCode::Io, "session database: " + m);
  }
  return {};
}

Result<SessionDb> SessionDb::open(const std::string& path, Mode mode) {
  SessionDb d;
  if (mode == Mode::ReadWrite) {  // a new state folder (a technician's --state, a first boot)
    (void)io::createFolders(std::filesystem::path(path).parent_path().string());  // synced
  }
  const int flags =
      mode == Mode::ReadWrite ? SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE : SQLITE_OPEN_READONLY;
  if (sqlite3_open_v2(path.c_str(), &d.db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    return fail(ErrorCode::Io, path + ": cannot open the session database: " +
                                   (d.db_ ? sqlite3_errmsg(d.db_) : "out of memory"));
  }
  sqlite3_busy_timeout(d.db_, 5000);
  if (auto r = d.exec("PRAGMA foreign_keys=ON;"); !r) return std::unexpected(r.error());
  if (mode == Mode::ReadWrite) {
    if (auto r = d.exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;"); !r) {
      return fail(ErrorCode::Io, path + ": " + r.error().message);
    }
  }
  {
    Statement st;
    if (sqlite3_prepare_v2(d.db_, "PRAGMA user_version;", -1, &st.s, nullptr) != SQLITE_OK ||
        sqlite3_step(st.s) != SQLITE_ROW) {
      return std::unexpected(d.sqlError(path + ": not a session database"));
    }
    d.version_ = sqlite3_column_int(st.s, 0);
  }
  if (d.version_ > kSchemaVersion) {
    return fail(ErrorCode::Unsupported, path + ": schema version " + std::to_string(d.version_) +
                                            " is newer than this firmware's " +
                                            std::to_string(kSchemaVersion) + "; left untouched");
  }
  if (d.version_ < kSchemaVersion) {
    if (mode == Mode::ReadOnly && d.version_ < kOldestReadableSchema) {
      return fail(ErrorCode::Unsupported, path + ": schema version " + std::to_string(d.version_) +
                                              " needs an upgrade; open it read-write once");
    }
    if (mode == Mode::ReadWrite) {
      if (auto r = d.migrate(); !r) return fail(r.error().code, path + ": " + r.error().message);
    }
  }
  return d;
}

Result<void> SessionDb::migrate() {
  while (version_ < kSchemaVersion) {
    if (auto r = exec("BEGIN IMMEDIATE;"); !r) return r;
    // Re-read under the write lock: another process may have migrated meanwhile.
    Statement st;
    sqlite3_prepare_v2(db_, "PRAGMA user_version;", -1, &st.s, nullptr);
    const int now = sqlite3_step(st.s) == SQLITE_ROW ? sqlite3_column_int(st.s, 0) : -1;
    if (now != version_) {
      exec("ROLLBACK;");
      if (now < 0 || now > kSchemaVersion) return fail(ErrorCode::Io, "schema changed under us");
      version_ = now;
      continue;
    }
    const std::string bump = "PRAGMA user_version=" + std::to_string(version_ + 1) + ";";
    auto r = exec(kMigrations[static_cast<std::size_t>(version_)]);
    if (r) r = exec(bump.c_str());
    if (r) r = exec("COMMIT;");
    if (!r) {
      exec("ROLLBACK;");
      return fail(ErrorCode::Io, "migration to schema " + std::to_string(version_ + 1) +
                                     " failed: " + r.error().message);
    }
    ++version_;
  }
  return {};
}

int SessionDb::schemaVersion() const {
  return version_;
}

int SessionDb::synchronousLevel() {
  Statement st;
  if (sqlite3_prepare_v2(db_, "PRAGMA synchronous;", -1, &st.s, nullptr) != SQLITE_OK ||
      sqlite3_step(st.s) != SQLITE_ROW) {
    return -1;
  }
  return sqlite3_column_int(st.s, 0);
}

Result<std::int64_t> SessionDb::dataVersion() {
  Statement st;
  if (sqlite3_prepare_v2(db_, "PRAGMA data_version;", -1, &st.s, nullptr) != SQLITE_OK ||
      sqlite3_step(st.s) != SQLITE_ROW) {
    return std::unexpected(sqlError("data_version"));
  }
  return sqlite3_column_int64(st.s, 0);
}

Result<std::string> SessionDb::integrityCheck() {
  Statement st;
  if (sqlite3_prepare_v2(db_, "PRAGMA integrity_check;", -1, &st.s, nullptr) != SQLITE_OK) {
    return std::unexpected(sqlError("integrity_check"));
  }
  std::string out;
  int rc;
  while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
    if (!out.empty()) out += "; ";
    out += columnText(st.s, 0);
  }
  if (rc != SQLITE_DONE) return std::unexpected(sqlError("integrity_check"));
  return out;
}

Result<std::vector<Profile>> SessionDb::profiles() {
  Statement st;
  if (sqlite3_prepare_v2(db_,
                         "SELECT id, name FROM profiles ORDER BY id != 1, name COLLATE NOCASE;", -1,
                         &st.s, nullptr) != SQLITE_OK) {
    return std::unexpected(sqlError("profiles"));
  }
  std::vector<Profile> out;
  int rc;
  while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
    Profile p{sqlite3_column_int64(st.s, 0), std::string(columnText(st.s, 1))};
    if (p.id <= 0 || !checkProfileName(p.name)) {
      return fail(ErrorCode::BadInput, "profile row " + std::to_string(p.id) + ": bad name");
    }
    out.push_back(std::move(p));
  }
  if (rc != SQLITE_DONE) return std::unexpected(sqlError("profiles"));
  return out;
}

Result<Profile> SessionDb::addProfile(std::string_view name) {
  if (auto ok = checkProfileName(name); !ok) return std::unexpected(ok.error());
  Statement st;
  if (sqlite3_prepare_v2(db_, "INSERT INTO profiles(name, created_ms) VALUES(?, ?);", -1, &st.s,
                         nullptr) != SQLITE_OK) {
    return std::unexpected(sqlError("add profile"));
  }
  sqlite3_bind_text(st.s, 1, name.data(), static_cast<int>(name.size()), SQLITE_TRANSIENT);
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  sqlite3_bind_int64(st.s, 2, std::chrono::duration_cast<std::chrono::milliseconds>(now).count());
  const int rc = sqlite3_step(st.s);
  if (rc == SQLITE_CONSTRAINT) {
    return fail(ErrorCode::InvalidArgument, "a profile named \"" + std::string(name) + "\" exists");
  }
  if (rc != SQLITE_DONE) return std::unexpected(sqlError("add profile"));
  return Profile{sqlite3_last_insert_rowid(db_), std::string(name)};
}

Result<void> SessionDb::renameProfile(std::string_view oldName, std::string_view newName) {
  if (auto ok = checkProfileName(newName); !ok) return ok;
  Statement st;
  if (sqlite3_prepare_v2(db_, "UPDATE profiles SET name = ? WHERE name = ? AND id != 1;", -1, &st.s,
                         nullptr) != SQLITE_OK) {
    return std::unexpected(sqlError("rename profile"));
  }
  sqlite3_bind_text(st.s, 1, newName.data(), static_cast<int>(newName.size()), SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 2, oldName.data(), static_cast<int>(oldName.size()), SQLITE_TRANSIENT);
  const int rc = sqlite3_step(st.s);
  if (rc == SQLITE_CONSTRAINT) {
    return fail(ErrorCode::InvalidArgument,
                "a profile named \"" + std::string(newName) + "\" exists");
  }
  if (rc != SQLITE_DONE) return std::unexpected(sqlError("rename profile"));
  if (sqlite3_changes(db_) == 0) {
    if (oldName == kGuestProfileName) {
      return fail(ErrorCode::InvalidArgument, "the guest profile keeps its name");
    }
    return fail(ErrorCode::NotFound, "no profile named \"" + std::string(oldName) + "\"");
  }
  return {};
}

Result<std::int64_t> SessionDb::insertSession(const SessionRecord& s) {
  if (!insert_ &&
      sqlite3_prepare_v3(db_,
                         "INSERT INTO sessions(profile_id, routine_id, routine_hash, start_ms, "
                         "feedback, duration_s, session_cost, joint_costs, limb_scores, reps, "
                         "reps_target, rom_reached, rom_target, rom_main, rom_per_repetition, "
                         "score) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?);",
                         -1, SQLITE_PREPARE_PERSISTENT, &insert_, nullptr) != SQLITE_OK) {
    return std::unexpected(sqlError("insert session"));
  }
  const std::string_view routine = s.routine();
  const std::string_view hash = s.hash();
  const auto joints = encodeFloats(s.jointCosts);
  const auto limbs = encodeFloats(s.limbScores);
  const auto reached = encodeFloats(s.reps.reached);
  const auto target = encodeFloats(s.reps.rangeTarget);
  std::vector<float> ranges;
  for (const MotionAngles& r : s.reps.repetitions())
    ranges.insert(ranges.end(), r.begin(), r.end());
  const auto perRepetition = encodeFloats(ranges);
  sqlite3_reset(insert_);
  sqlite3_clear_bindings(insert_);
  sqlite3_bind_int64(insert_, 1, s.profileId);
  sqlite3_bind_text(insert_, 2, routine.data(), static_cast<int>(routine.size()), SQLITE_TRANSIENT);
  sqlite3_bind_text(insert_, 3, hash.data(), static_cast<int>(hash.size()), SQLITE_TRANSIENT);
  sqlite3_bind_int64(insert_, 4, s.startUnixMs);
  sqlite3_bind_int(insert_, 5, s.feedback ? 1 : 0);
  sqlite3_bind_double(insert_, 6, static_cast<double>(s.durationS));
  sqlite3_bind_double(insert_, 7, static_cast<double>(s.sessionCost));
  sqlite3_bind_blob(insert_, 8, joints.data(), static_cast<int>(joints.size()), SQLITE_TRANSIENT);
  sqlite3_bind_blob(insert_, 9, limbs.data(), static_cast<int>(limbs.size()), SQLITE_TRANSIENT);
  if (s.reps.known()) {  // else NULL: the routine does not repeat a movement
    sqlite3_bind_int64(insert_, 10, s.reps.counted);
    sqlite3_bind_int64(insert_, 11, s.reps.target);
    sqlite3_bind_blob(insert_, 12, reached.data(), static_cast<int>(reached.size()),
                      SQLITE_TRANSIENT);
    sqlite3_bind_blob(insert_, 13, target.data(), static_cast<int>(target.size()),
                      SQLITE_TRANSIENT);
    sqlite3_bind_int(insert_, 14, s.reps.mainAngle);
    sqlite3_bind_blob(insert_, 15, perRepetition.data(), static_cast<int>(perRepetition.size()),
                      SQLITE_TRANSIENT);
  }
  if (s.score != kScoreUnknown) sqlite3_bind_int(insert_, 16, s.score);
  const int rc = sqlite3_step(insert_);
  sqlite3_reset(insert_);
  if (rc != SQLITE_DONE) return std::unexpected(sqlError("insert session"));
  return sqlite3_last_insert_rowid(db_);
}

Result<std::vector<StoredSession>> SessionDb::sessions(std::optional<std::int64_t> profileId,
                                                       std::optional<std::string_view> routineId) {
  Statement st;
  // An older database opened read-only lacks the later columns: they read as NULL.
  const std::string repColumns =
      std::string(version_ >= 2 ? "reps, reps_target, rom_reached, rom_target, rom_main"
                                : "NULL, NULL, NULL, NULL, NULL") +
      (version_ >= 3 ? ", rom_per_repetition" : ", NULL") + (version_ >= 4 ? ", score" : ", NULL");
  const std::string select =
      "SELECT id, profile_id, routine_id, routine_hash, start_ms, feedback, "
      "duration_s, session_cost, joint_costs, limb_scores, " +
      repColumns +
      " FROM sessions "
      "WHERE (?1 IS NULL OR profile_id = ?1) AND (?2 IS NULL OR routine_id = ?2) "
      "ORDER BY profile_id, routine_id, start_ms, id;";
  if (sqlite3_prepare_v2(db_, select.c_str(), -1, &st.s, nullptr) != SQLITE_OK) {
    return std::unexpected(sqlError("read sessions"));
  }
  if (profileId) sqlite3_bind_int64(st.s, 1, *profileId);
  if (routineId) {
    sqlite3_bind_text(st.s, 2, routineId->data(), static_cast<int>(routineId->size()),
                      SQLITE_TRANSIENT);
  }
  std::vector<StoredSession> out;
  int rc;
  while ((rc = sqlite3_step(st.s)) == SQLITE_ROW) {
    SessionRow row;
    row.id = sqlite3_column_int64(st.s, 0);
    row.profileId = sqlite3_column_int64(st.s, 1);
    row.routineId = columnText(st.s, 2);
    row.routineHash = columnText(st.s, 3);
    row.startUnixMs = sqlite3_column_int64(st.s, 4);
    row.feedback = sqlite3_column_int64(st.s, 5);
    row.durationS = sqlite3_column_double(st.s, 6);
    row.sessionCost = sqlite3_column_double(st.s, 7);
    row.jointCosts = columnBlob(st.s, 8);
    row.limbScores = columnBlob(st.s, 9);
    const auto optionalInt = [&](int col) -> std::optional<std::int64_t> {
      if (sqlite3_column_type(st.s, col) == SQLITE_NULL) return std::nullopt;
      return sqlite3_column_int64(st.s, col);
    };
    row.reps = optionalInt(10);
    row.repsTarget = optionalInt(11);
    row.romReached = columnBlob(st.s, 12);
    row.romTarget = columnBlob(st.s, 13);
    row.romMain = sqlite3_column_int64(st.s, 14);
    row.romPerRepetition = columnBlob(st.s, 15);
    row.score = optionalInt(16);
    auto rec = decodeSessionRow(row);
    if (!rec) return std::unexpected(rec.error());
    out.push_back({row.id, *rec});
  }
  if (rc != SQLITE_DONE) return std::unexpected(sqlError("read sessions"));
  return out;
}

}  // namespace tandem::store
