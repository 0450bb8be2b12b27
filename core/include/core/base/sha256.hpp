#pragma once
// SHA-256 as core sees it: the digest's type and the hash as a value. Core takes no library and
// hashes nothing itself; where a file format carries a checksum (routine_file.hpp,
// calibration_file.hpp) the caller passes the hash in: on the box libsodium's
// crypto_hash_sha256 (firmware's io/sha256.hpp).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace tandem {

using Sha256Digest = std::array<std::uint8_t, 32>;

// The SHA-256 of parts taken as one buffer, in order, as 64 lower-case hex digits (what the
// files' "sha256:" lines hold).
using Sha256Hex = std::string (*)(std::span<const std::span<const std::byte>> parts);

}  // namespace tandem
