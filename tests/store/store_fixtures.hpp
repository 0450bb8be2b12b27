#pragma once
// Shared fixtures of the store tier: a test's files (test_files.hpp), routines made from a
// synthetic performer, sessions with deterministic contents.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "core/routine.hpp"
#include "store/session_record.hpp"
#include "store/session_row.hpp"
#include "test_files.hpp"

namespace tandem::test {

// A valid routine of the given id and version (a synthetic arm raise; `frames` long).
Routine makeRoutine(const std::string& id, std::uint32_t version, std::size_t frames = 30);
std::string routineFile(const Routine& r);  // its encoded bytes
// Session k's contents, a function of k only (so that a checker can recompute it).
store::SessionRecord sessionNumber(std::uint64_t k, std::int64_t profileId = 1,
                                   const std::string& routine = "arm-raise");
// A session's schema 1 columns as the decoder reads them back (row id 7, 30 s, cost 2, feedback
// given; the later schemas' columns NULL): the blobs the row points into live in `blobs`, which
// must outlive the row and its copies.
struct SessionRowBlobs {
  std::vector<std::byte> jointCosts, limbScores;
};
store::SessionRow schemaOneRow(const store::SessionRecord& record, SessionRowBlobs& blobs);
// Sessions 0 .. count-1 (sessionNumber) of profileId, stored in the state folder's database.
Result<void> storeSessions(const std::filesystem::path& state, std::uint64_t count,
                           std::int64_t profileId);
// Runs raw SQL on the database at `path` (an old schema written by hand, a row corrupted on
// purpose); a statement that fails fails the test with SQLite's message.
void runSql(const std::string& path, const char* sql);
// A state folder as the export finds it after a few sessions: the profile Maria (the first after
// the guest, id 2) and three of her sessions of arm raises.
Result<void> stateOfMariaAndThreeSessions(const std::filesystem::path& state);

}  // namespace tandem::test
