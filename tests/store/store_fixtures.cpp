#include "store_fixtures.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "core/body_frame.hpp"
#include "core/routine_file.hpp"
#include "io/sha256.hpp"
#include "store/session_db.hpp"
#include "synthetic_person.hpp"

namespace tandem::test {

Routine makeRoutine(const std::string& id, std::uint32_t version, std::size_t frames) {
  Routine r;
  r.id = id;
  r.version = version;
  r.name = "Routine " + id;
  r.description = "version " + std::to_string(version);
  r.author = "Tandem test";
  r.recorded = "2026-12-15";
  const auto sensor = perform(armRaise, frames);
  const auto body = bodyFrameOfRecording(sensor);
  r.frames.resize(sensor.size());
  for (std::size_t k = 0; k < sensor.size(); ++k) toBodyFrame(sensor[k], *body, r.frames[k]);
  return r;
}

std::string routineFile(const Routine& r) {
  const auto b = encodeRoutine(r, io::sha256Hex);
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

store::SessionRecord sessionNumber(std::uint64_t k, std::int64_t profileId,
                                   const std::string& routine) {
  store::SessionRecord s;
  s.profileId = profileId;
  store::SessionRecord::setText(s.routineId, routine);
  store::SessionRecord::setText(s.routineHash, "hash-" + std::to_string(k % 7));
  s.startUnixMs = 1'765'000'000'000 + static_cast<std::int64_t>(k) * 60'000;
  s.feedback = k % 3 != 0;
  s.durationS = 30.0f + static_cast<float>(k % 11);
  s.sessionCost = 1.0f + 0.125f * static_cast<float>(k % 13);
  for (std::size_t j = 0; j < s.jointCosts.size(); ++j) {
    s.jointCosts[j] = j == 0 ? 0.0f : 0.01f * static_cast<float>((k + j) % 17);
  }
  for (std::size_t l = 0; l < s.limbScores.size(); ++l) {
    s.limbScores[l] = static_cast<float>((k * 7 + l) % 101) / 100.0f;
  }
  return s;
}

store::SessionRow schemaOneRow(const store::SessionRecord& record, SessionRowBlobs& blobs) {
  blobs.jointCosts = store::encodeFloats(record.jointCosts);
  blobs.limbScores = store::encodeFloats(record.limbScores);
  store::SessionRow row;
  row.id = 7;
  row.profileId = 1;
  row.routineId = record.routine();
  row.routineHash = record.hash();
  row.startUnixMs = record.startUnixMs;
  row.feedback = 1;
  row.durationS = 30;
  row.sessionCost = 2;
  row.jointCosts = blobs.jointCosts;
  row.limbScores = blobs.limbScores;
  return row;
}

Result<void> storeSessions(const std::filesystem::path& state, std::uint64_t count,
                           std::int64_t profileId) {
  auto db = store::SessionDb::open(store::sessionDbPath(state.string()));
  if (!db) return std::unexpected(db.error());
  for (std::uint64_t k = 0; k < count; ++k) {
    if (auto r = db->insertSession(sessionNumber(k, profileId)); !r)
      return std::unexpected(r.error());
  }
  return {};
}

Result<void> stateOfMariaAndThreeSessions(const std::filesystem::path& state) {
  std::filesystem::create_directories(state);
  std::int64_t maria = 0;
  {
    auto db = store::SessionDb::open(store::sessionDbPath(state.string()));
    if (!db) return std::unexpected(db.error());
    auto p = db->addProfile("Maria");
    if (!p) return std::unexpected(p.error());
    maria = p->id;
  }
  return storeSessions(state, 3, maria);
}

void runSql(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK)
    ADD_FAILURE() << path << ": " << (db ? sqlite3_errmsg(db) : "out of memory");
  else if (sqlite3_exec(db, sql, nullptr, nullptr, nullptr) != SQLITE_OK)
    ADD_FAILURE() << path << ": " << sqlite3_errmsg(db);
  sqlite3_close(db);
}

}  // namespace tandem::test
