#pragma once
// What the last `tandem export` did, for the kiosk's screen (SPEC §8): the export writes it into
// the state folder (atomically) whatever the outcome, refusals included, and the kiosk reads it
// off the loop (store/export_watch.hpp). It names no one: counts, sealed or not, or the reason.
//
// The file: "tandem-export-status 1", then "outcome sealed|plaintext|refused|failed",
// "reports N", "sessions N" and "reason TEXT" (one line; empty when exported), one per line.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "core/result.hpp"

namespace tandem::store {

inline constexpr std::string_view kExportStatusFile = "export-status";
// A reason longer than this is cut (at a word): it is shown on one line of the screen.
inline constexpr std::size_t kExportReasonMax = 120;

enum class ExportOutcome : std::uint8_t { Sealed, Plaintext, Refused, Failed };

struct ExportStatus {
  ExportOutcome outcome = ExportOutcome::Failed;
  std::size_t reports = 0;   // report files written (README.txt not counted)
  std::size_t sessions = 0;  // rows in them
  std::string reason;        // refused or failed: why, in words
};

std::string encodeExportStatus(const ExportStatus& s);
std::optional<ExportStatus> decodeExportStatus(std::string_view text);
// Writes <stateDir>/export-status atomically (mode 0644: the kiosk's user reads what root wrote).
Result<void> writeExportStatus(const std::string& stateDir, const ExportStatus& s);

}  // namespace tandem::store
