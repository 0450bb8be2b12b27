#pragma once
// Session reports sealed for the clinic (SPEC §8): health data leaves the box only encrypted to
// the public keys in [export] recipients. A sealed report is libsodium's sealed box
// (crypto_box_seal: an ephemeral X25519 key, XSalsa20-Poly1305) to each recipient's key, the
// X25519 form of its Ed25519 public key (`tandem keygen`; libsodium's
// crypto_sign_ed25519_pk_to_curve25519), so that anyone with the stick reads nothing but sizes.
// File: "tandem-sealed-report 1\n", then per recipient a 4-byte big-endian length and the box.
// The box holds "<report file name>\n<report bytes>": the name, which carries the profile's and
// the routine's, is inside the seal too.

#include <span>
#include <string>
#include <string_view>

#include "bundle/keys.hpp"
#include "core/result.hpp"

namespace tandem::store {

inline constexpr std::string_view kSealedMagic = "tandem-sealed-report 1\n";

Result<std::string> sealReport(std::string_view name, std::string_view text,
                               std::span<const bundle::PublicKeyBytes> recipients);

struct UnsealedReport {
  std::string name;  // the report's own file name (e.g. "3-Ana-bar-curl.csv")
  std::string text;
};
// Opens the box meant for this secret key (an Ed25519 secret key from `tandem keygen`).
Result<UnsealedReport> unsealReport(std::string_view sealed, const bundle::SecretKeyBytes& secret);

}  // namespace tandem::store
