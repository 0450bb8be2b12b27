#pragma once
// A routine bundle's manifest (SPEC §9): what a technician signed. Text, so that it can be read:
//
//   tandem-bundle 1
//   key: <64 hex digits>                          the Ed25519 public key that signed it
//   routine: <file> <version> <bytes> <sha256>    one line per routine file in the bundle
//   end
//
// Beside it on the stick: manifest.sig, the detached Ed25519 signature of the manifest's exact
// bytes (128 hex digits and a line break), and the routine files. The decoder is pure and
// checks every field and limit; it is fuzzed (tests/fuzz).

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/sha256.hpp"
#include "core/result.hpp"

namespace tandem::bundle {

inline constexpr std::string_view kManifestName = "manifest";
inline constexpr std::string_view kSignatureName = "manifest.sig";
inline constexpr std::size_t kMaxManifestBytes = 64 * 1024;
inline constexpr std::size_t kMaxBundleRoutines = 64;       // a gym's whole routine set, with room
inline constexpr std::size_t kMaxBundleBytes = 256u << 20;  // all routine files together
inline constexpr std::size_t kMaxFileNameBytes = 128;

using PublicKeyBytes = std::array<std::uint8_t, 32>;
using SignatureBytes = std::array<std::uint8_t, 64>;

struct ManifestEntry {
  std::string file;
  std::uint32_t version = 0;
  std::uint64_t bytes = 0;
  Sha256Digest sha256{};
};

struct Manifest {
  PublicKeyBytes key{};
  std::vector<ManifestEntry> routines;
};

std::string encodeManifest(const Manifest& m);
Result<Manifest> decodeManifest(std::string_view text);

// Why a name from a stick or a manifest is not a plain file name in one folder, or nothing:
// "path traversal in name" (a '/', a '\', "..", "."), "hidden name" (leading '.'), "name too
// long", "name not printable".
std::optional<std::string> fileNameProblem(std::string_view name);


std::string encodeSignature(const SignatureBytes& s);
Result<SignatureBytes> decodeSignature(std::string_view text);

}  // namespace tandem::bundle
