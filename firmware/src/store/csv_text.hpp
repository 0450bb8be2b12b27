#pragma once
// The text of the technician's CSV files (SPEC §8): a cell, a column name, a time in UTC. One
// place, so that the session report and the profile report quote and date alike.

#include <cstdint>
#include <string>
#include <string_view>

namespace tandem::store {

// RFC 4180 quoting (a cell holding , " CR or LF is put in quotes, a quote doubled), and a cell
// starting with = + - @ prefixed with ' so that a spreadsheet shows it rather than running it
// as a formula.
std::string csvCell(std::string_view text);

// Words as a column name: spaces made '_' ("knee flexion" -> "knee_flexion").
std::string csvColumnName(std::string_view words);

// A Unix time in milliseconds, in UTC, as strftime's format writes it (at most 31 characters).
std::string utcText(std::int64_t unixMs, const char* format);

}  // namespace tandem::store
