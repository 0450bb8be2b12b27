#include "store/session_row.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

namespace tandem::store {
namespace {

constexpr std::int64_t kLatestPlausibleMs = 7'258'118'400'000;  // 2200-01-01
constexpr double kLongestSessionS = 86'400;

bool printable(std::string_view s) {
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return false;
  }
  return true;
}

Result<void> decodeFloats(std::span<const std::byte> blob, std::span<float> out) {
  if (blob.size() != out.size() * sizeof(float)) {
    return fail(ErrorCode::BadInput, "holds " + std::to_string(blob.size()) + " bytes, not " +
                                         std::to_string(out.size() * sizeof(float)));
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint32_t bits = 0;
    for (std::size_t b = 0; b < 4; ++b) {
      bits |= static_cast<std::uint32_t>(std::to_integer<std::uint8_t>(blob[4 * i + b])) << (8 * b);
    }
    out[i] = std::bit_cast<float>(bits);
  }
  return {};
}

bool sameAngles(const MotionAngles& a, const MotionAngles& b) {
  for (std::size_t k = 0; k < kMotionAngleCount; ++k)
    if (std::bit_cast<std::uint32_t>(a[k]) != std::bit_cast<std::uint32_t>(b[k])) return false;
  return true;
}

bool plausibleRange(float deg) {
  return std::isnan(deg) || (deg >= 0 && deg <= 360);
}

}  // namespace

bool operator==(const SessionReps& a, const SessionReps& b) {
  return a.counted == b.counted && a.target == b.target && a.mainAngle == b.mainAngle &&
         sameAngles(a.reached, b.reached) && sameAngles(a.rangeTarget, b.rangeTarget) &&
         a.kept == b.kept &&
         std::equal(a.repetitions().begin(), a.repetitions().end(), b.repetitions().begin(),
                    sameAngles);
}

bool operator==(const SessionRecord& a, const SessionRecord& b) {
  return a.profileId == b.profileId && a.routineId == b.routineId &&
         a.routineHash == b.routineHash && a.startUnixMs == b.startUnixMs &&
         a.feedback == b.feedback && a.durationS == b.durationS && a.sessionCost == b.sessionCost &&
         a.score == b.score && a.jointCosts == b.jointCosts && a.limbScores == b.limbScores &&
         a.reps == b.reps;
}

std::vector<std::byte> encodeFloats(std::span<const float> values) {
  std::vector<std::byte> out;
  out.reserve(values.size() * 4);
  for (float v : values) {
    const auto bits = std::bit_cast<std::uint32_t>(v);
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::byte>((bits >> (8 * b)) & 0xffu));
  }
  return out;
}

Result<SessionRecord> decodeSessionRow(const SessionRow& row) {
  const std::string where = "session row " + std::to_string(row.id) + ": ";
  auto bad = [&](std::string_view column, std::string why) {
    return fail(ErrorCode::BadInput, where + std::string(column) + " " + why);
  };
  SessionRecord r;
  if (row.profileId <= 0) return bad("profile", "is not a profile id");
  r.profileId = row.profileId;
  if (row.routineId.empty() || row.routineId.size() >= kRoutineIdCapacity ||
      !printable(row.routineId)) {
    return bad("routine", "is empty, too long or not printable");
  }
  if (row.routineHash.size() >= kRoutineHashCapacity || !printable(row.routineHash)) {
    return bad("routine_hash", "is too long or not printable");
  }
  SessionRecord::setText(r.routineId, row.routineId);
  SessionRecord::setText(r.routineHash, row.routineHash);
  if (row.startUnixMs <= 0 || row.startUnixMs > kLatestPlausibleMs) {
    return bad("start_ms", "is not a time between 1970 and 2200");
  }
  r.startUnixMs = row.startUnixMs;
  if (row.feedback != 0 && row.feedback != 1) return bad("feedback", "is neither 0 nor 1");
  r.feedback = row.feedback == 1;
  if (!std::isfinite(row.durationS) || row.durationS < 0 || row.durationS > kLongestSessionS) {
    return bad("duration_s", "is not a duration within a day");
  }
  r.durationS = static_cast<float>(row.durationS);
  if (!std::isfinite(row.sessionCost) || row.sessionCost < 0 ||
      row.sessionCost > std::numeric_limits<float>::max()) {
    return bad("session_cost", "is not a finite cost >= 0");
  }
  r.sessionCost = static_cast<float>(row.sessionCost);
  if (auto d = decodeFloats(row.jointCosts, r.jointCosts); !d) {
    return bad("joint_costs", d.error().message);
  }
  for (float c : r.jointCosts) {
    if (!std::isfinite(c) || c < 0)
      return bad("joint_costs", "holds a cost that is not finite >= 0");
  }
  if (auto d = decodeFloats(row.limbScores, r.limbScores); !d) {
    return bad("limb_scores", d.error().message);
  }
  for (float z : r.limbScores) {
    if (!(z >= 0 && z <= 1)) return bad("limb_scores", "holds a score outside [0, 1]");
  }
  if (row.score) {
    if (*row.score < 0 || *row.score > 100) return bad("score", "is not a score from 0 to 100");
    r.score = static_cast<std::int16_t>(*row.score);
  }
  if (row.reps.has_value() != row.repsTarget.has_value())
    return bad("reps", "and reps_target are not both given");
  if (!row.repsTarget) return r;  // stored before repetitions were counted
  if (*row.repsTarget < 1 || *row.repsTarget > kMostRepetitions)
    return bad("reps_target", "is not a number of repetitions");
  if (*row.reps < 0 || *row.reps > kMostRepetitions)
    return bad("reps", "is not a number of repetitions");
  r.reps.counted = static_cast<std::uint32_t>(*row.reps);
  r.reps.target = static_cast<std::uint32_t>(*row.repsTarget);
  if (auto d = decodeFloats(row.romReached, r.reps.reached); !d)
    return bad("rom_reached", d.error().message);
  if (auto d = decodeFloats(row.romTarget, r.reps.rangeTarget); !d)
    return bad("rom_target", d.error().message);
  for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
    if (!plausibleRange(r.reps.reached[a]) || !plausibleRange(r.reps.rangeTarget[a]))
      return bad("rom", "holds a range outside 0..360 degrees");
    if (!std::isnan(r.reps.reached[a]) && std::isnan(r.reps.rangeTarget[a]))
      return bad("rom_reached", "holds a range without its target");
  }
  if (row.romMain < 0 || row.romMain >= static_cast<std::int64_t>(kMotionAngleCount))
    return bad("rom_main", "is not a motion angle");
  r.reps.mainAngle = static_cast<std::uint8_t>(row.romMain);
  // Schema 3: the ranges per repetition, whole repetitions of kMotionAngleCount floats.
  constexpr std::size_t kRepetitionBytes = kMotionAngleCount * sizeof(float);
  const std::size_t kept = row.romPerRepetition.size() / kRepetitionBytes;
  if (row.romPerRepetition.size() % kRepetitionBytes != 0 || kept > r.reps.counted ||
      kept > kRepetitionsKept)
    return bad("rom_per_repetition", "is not the ranges of counted repetitions");
  r.reps.kept = static_cast<std::uint32_t>(kept);
  for (std::size_t k = 0; k < kept; ++k) {
    MotionAngles& ranges = r.reps.perRepetition[k];
    if (auto d = decodeFloats(row.romPerRepetition.subspan(k * kRepetitionBytes, kRepetitionBytes),
                              ranges);
        !d)
      return bad("rom_per_repetition", d.error().message);
    for (std::size_t a = 0; a < kMotionAngleCount; ++a) {
      if (!plausibleRange(ranges[a]))
        return bad("rom_per_repetition", "holds a range outside 0..360 degrees");
      if (!std::isnan(ranges[a]) && std::isnan(r.reps.rangeTarget[a]))
        return bad("rom_per_repetition", "holds a range without its target");
    }
  }
  return r;
}

}  // namespace tandem::store
