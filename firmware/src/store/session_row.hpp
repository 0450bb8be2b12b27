#pragma once
// A session row as read back from the database, before it is trusted: the raw column values and
// their decoder, which validates every field (a database edited by hand, a bit flipped on the
// card, or a future schema must not put a NaN or a name of 10 MB on the result screen). Pure: no
// SQLite here, so that the decoder is fuzzed on bytes.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.hpp"
#include "store/session_record.hpp"

namespace tandem::store {

struct SessionRow {
  std::int64_t id = 0;
  std::int64_t profileId = 0;
  std::string_view routineId;
  std::string_view routineHash;
  std::int64_t startUnixMs = 0;
  std::int64_t feedback = 0;
  double durationS = 0;
  double sessionCost = 0;
  std::span<const std::byte> jointCosts;  // kJointCount float32, little-endian
  std::span<const std::byte> limbScores;  // kLimbCount float32, little-endian
  // Schema 2 (NULL in a session stored before: no repetitions known, the spans empty).
  std::optional<std::int64_t> reps, repsTarget;
  std::span<const std::byte> romReached;  // kMotionAngleCount float32, NaN where not worked
  std::span<const std::byte> romTarget;
  std::int64_t romMain = 0;
  // Schema 3 (NULL, empty, before): per kept repetition kMotionAngleCount float32 ranges.
  std::span<const std::byte> romPerRepetition;
  // Schema 4 (NULL before): the 0-100 score the result showed.
  std::optional<std::int64_t> score;
};

// The blob columns: float32 values, little-endian.
inline constexpr std::int64_t kMostRepetitions = 10'000;

std::vector<std::byte> encodeFloats(std::span<const float> values);

// Every field checked: ids positive, names printable and within their capacity, times plausible
// (1970..2200), durations within a day, costs finite and >= 0, scores in [0, 1], blob sizes exact;
// repetitions 0..kMostRepetitions of a target 1..kMostRepetitions (or both NULL), ranges NaN or
// within 0..360 degrees, a target wherever a range was reached; ranges per repetition for at
// most the counted repetitions (and kRepetitionsKept), each checked as the mean ranges are.
// The error names the row and the column.
Result<SessionRecord> decodeSessionRow(const SessionRow& row);

}  // namespace tandem::store
