#pragma once
// Session reports for a technician (SPEC §8): one CSV per profile and routine, one row per
// session, plus README.txt saying what the columns mean. Every file is written atomically
// (io/atomic_file.hpp) and the target's file system synced before the export reports done, so a
// stick pulled after "done" holds whole files.

#include <cstddef>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "io/atomic_file.hpp"
#include "store/session_db.hpp"

namespace tandem::store {

struct ExportSummary {
  std::vector<std::string> files;  // CSV names written, README.txt not counted
  std::size_t sessions = 0;
};

// "<profile id>-<profile>-<routine>.csv" with every byte outside [A-Za-z0-9._-] made '_'.
std::string reportFileName(const Profile& p, std::string_view routine);
// The CSV header and one session's row (RFC 4180 quoting; a cell starting with = + - @ is
// prefixed with ' so that a spreadsheet does not run it as a formula).
std::string reportHeader();
std::string reportRow(const StoredSession& s, const Profile& p);
std::string reportReadme();

Result<ExportSummary> exportReports(SessionDb& db, const io::DirFd& target);

}  // namespace tandem::store
