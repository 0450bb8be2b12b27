// Fuzz target: the routine file decoder (SPEC §9, §12). Whatever decodes must be a valid routine
// whose canonical encoding decodes again to the same bytes; every refusal says why.

#include <cstddef>
#include <cstdint>
#include <span>

#include "core/routine_file.hpp"
#include "io/sha256.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto r = tandem::decodeRoutine(std::as_bytes(std::span(data, size)), tandem::io::sha256Hex);
  if (r) {
    if (!tandem::validateRoutine(*r)) __builtin_trap();
    const auto again = tandem::encodeRoutine(*r, tandem::io::sha256Hex);
    auto back = tandem::decodeRoutine(again, tandem::io::sha256Hex);
    if (!back || tandem::encodeRoutine(*back, tandem::io::sha256Hex) != again) __builtin_trap();
  } else if (r.error().message.empty()) {
    __builtin_trap();
  }
  return 0;
}
