#pragma once
// Session reports for a technician (SPEC §8): one CSV per profile and routine, one row per
// session, plus README.txt saying what the columns mean; each report sealed to the clinic's keys,
// or plaintext where configured. Every file is written atomically (io/atomic_file.hpp) and the
// target's file system synced before the export reports done, so a stick pulled after "done"
// holds whole files.

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "bundle/manifest.hpp"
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

// Plaintext: the CSV files under their names (profile and routine readable by anyone with the
// stick); `tandem export` writes these only with [export] plaintext = true.
Result<ExportSummary> exportReports(SessionDb& db, const io::DirFd& target);
// Sealed (report_seal.hpp): report-001.sealed, ... in the plaintext's order, and a README that
// names no one; no byte of a profile's or a routine's name is readable.
std::string sealedReadme();
Result<ExportSummary> exportSealedReports(SessionDb& db, const io::DirFd& target,
                                          std::span<const bundle::PublicKeyBytes> recipients);

}  // namespace tandem::store
