#include "store/session_row.hpp"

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

}  // namespace

bool operator==(const SessionRecord& a, const SessionRecord& b) {
  return a.profileId == b.profileId && a.routineId == b.routineId &&
         a.routineHash == b.routineHash && a.startUnixMs == b.startUnixMs &&
         a.feedback == b.feedback && a.durationS == b.durationS && a.sessionCost == b.sessionCost &&
         a.jointCosts == b.jointCosts && a.limbScores == b.limbScores;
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
  return r;
}

}  // namespace tandem::store
