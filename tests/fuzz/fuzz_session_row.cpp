// Fuzz target: the session row decoder (SPEC §12: the database rows read back are validated).
// The input is split into the row's columns: 8-byte little-endian integers and doubles for
// profile, start, feedback, duration and cost, then length-prefixed routine id and hash, then the
// rest as the two blobs (80 bytes of joint costs, the remainder limb scores).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "store/session_row.hpp"

namespace {

struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  template <class T>
  T take() {
    T v{};
    const std::size_t k = n < sizeof v ? n : sizeof v;
    std::memcpy(&v, p, k);
    p += k;
    n -= k;
    return v;
  }
  std::string_view text() {
    std::size_t len = take<std::uint8_t>();
    if (len > n) len = n;
    const std::string_view s(reinterpret_cast<const char*>(p), len);
    p += len;
    n -= len;
    return s;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Reader in{data, size};
  tandem::store::SessionRow row;
  row.id = 1;
  row.profileId = in.take<std::int64_t>();
  row.startUnixMs = in.take<std::int64_t>();
  row.feedback = in.take<std::int64_t>();
  row.durationS = in.take<double>();
  row.sessionCost = in.take<double>();
  row.routineId = in.text();
  row.routineHash = in.text();
  const auto* rest = reinterpret_cast<const std::byte*>(in.p);
  const std::size_t joints = in.n < 80 ? in.n : 80;
  row.jointCosts = {rest, joints};
  row.limbScores = {rest + joints, in.n - joints};
  auto r = tandem::store::decodeSessionRow(row);
  if (!r) {
    if (r.error().message.empty()) __builtin_trap();  // every refusal says why
    return 0;
  }
  // What decodes is what the result screen and the export may use.
  if (!std::isfinite(r->sessionCost) || r->sessionCost < 0 || r->routine().empty())
    __builtin_trap();
  for (float z : r->limbScores) {
    if (!(z >= 0 && z <= 1)) __builtin_trap();
  }
  const auto j = tandem::store::encodeFloats(r->jointCosts);
  if (j.size() != row.jointCosts.size() || std::memcmp(j.data(), row.jointCosts.data(), j.size())) {
    __builtin_trap();
  }
  return 0;
}
