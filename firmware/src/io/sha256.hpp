#pragma once
// SHA-256 and hex, libsodium's (crypto_hash_sha256, sodium_bin2hex, sodium_hex2bin): the one
// hash of the tree, for the routine and calibration files' checksums, the routines' content hash
// and the bundles' manifests.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "core/base/sha256.hpp"

namespace tandem::io {

Sha256Digest sha256(std::span<const std::byte> bytes);

// The digest of parts taken as one buffer, as lower-case hex: core's Sha256Hex.
std::string sha256Hex(std::span<const std::span<const std::byte>> parts);
std::string sha256Hex(std::string_view text);

// Lower-case hex, two digits a byte.
std::string toHex(std::span<const std::uint8_t> bytes);
// Exactly 2 * out.size() hex digits (either case), nothing else.
bool fromHex(std::string_view hex, std::span<std::uint8_t> out);

}  // namespace tandem::io
