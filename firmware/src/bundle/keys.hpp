#pragma once
// Ed25519 keys and signatures for routine bundles (SPEC §9, §12), through libsodium. Key files are
// one line of text:
//   tandem-ed25519-public <64 hex digits>      (shareable; the box lists it in import.trusted_keys)
//   tandem-ed25519-secret <128 hex digits>     (the technician's laptop only; written mode 0600)

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "bundle/manifest.hpp"
#include "core/result.hpp"

namespace tandem::bundle {

using SecretKeyBytes = std::array<std::uint8_t, 64>;

struct KeyPair {
  PublicKeyBytes publicKey{};
  SecretKeyBytes secretKey{};
};

// libsodium's sodium_init(); false when the library cannot start (no entropy source).
bool cryptoReady();
Result<KeyPair> generateKeyPair();

std::string encodePublicKey(const PublicKeyBytes& k);
std::string encodeSecretKey(const SecretKeyBytes& k);
Result<PublicKeyBytes> decodePublicKey(std::string_view text);
Result<SecretKeyBytes> decodeSecretKey(std::string_view text);
Result<PublicKeyBytes> loadPublicKey(const std::string& path);
Result<SecretKeyBytes> loadSecretKey(const std::string& path);
// The public half of a secret key (libsodium keeps it in the second 32 bytes).
PublicKeyBytes publicKeyOf(const SecretKeyBytes& k);

SignatureBytes signDetached(std::string_view message, const SecretKeyBytes& k);
bool verifyDetached(std::string_view message, const SignatureBytes& s, const PublicKeyBytes& k);

}  // namespace tandem::bundle
