#include "store/report_seal.hpp"

#include <sodium.h>

#include <cstdint>
#include <vector>

namespace tandem::store {

Result<std::string> sealReport(std::string_view name, std::string_view text,
                               std::span<const bundle::PublicKeyBytes> recipients) {
  if (!bundle::cryptoReady()) return fail(ErrorCode::Unsupported, "libsodium cannot start");
  if (recipients.empty()) return fail(ErrorCode::InvalidArgument, "no recipient to seal to");
  std::string payload(name);
  payload += '\n';
  payload.append(text);
  std::string out(kSealedMagic);
  std::vector<unsigned char> box(payload.size() + crypto_box_SEALBYTES);
  for (const bundle::PublicKeyBytes& edPublic : recipients) {
    unsigned char x25519[crypto_box_PUBLICKEYBYTES];
    if (crypto_sign_ed25519_pk_to_curve25519(x25519, edPublic.data()) != 0)
      return fail(ErrorCode::BadInput, "a recipient's public key is not a valid Ed25519 key");
    if (crypto_box_seal(box.data(), reinterpret_cast<const unsigned char*>(payload.data()),
                        payload.size(), x25519) != 0)
      return fail(ErrorCode::Io, "sealing a report failed");
    const auto n = static_cast<std::uint32_t>(box.size());
    for (int shift = 24; shift >= 0; shift -= 8) out += static_cast<char>((n >> shift) & 0xff);
    out.append(reinterpret_cast<const char*>(box.data()), box.size());
  }
  return out;
}

Result<UnsealedReport> unsealReport(std::string_view sealed, const bundle::SecretKeyBytes& secret) {
  if (!bundle::cryptoReady()) return fail(ErrorCode::Unsupported, "libsodium cannot start");
  if (!sealed.starts_with(kSealedMagic))
    return fail(ErrorCode::BadInput, "not a sealed tandem report");
  unsigned char edPublic[crypto_sign_PUBLICKEYBYTES];
  crypto_sign_ed25519_sk_to_pk(edPublic, secret.data());
  unsigned char xPublic[crypto_box_PUBLICKEYBYTES], xSecret[crypto_box_SECRETKEYBYTES];
  if (crypto_sign_ed25519_pk_to_curve25519(xPublic, edPublic) != 0 ||
      crypto_sign_ed25519_sk_to_curve25519(xSecret, secret.data()) != 0)
    return fail(ErrorCode::BadInput, "the secret key is not a valid Ed25519 key");
  std::string_view rest = sealed.substr(kSealedMagic.size());
  std::vector<unsigned char> plain;
  while (!rest.empty()) {
    if (rest.size() < 4) return fail(ErrorCode::BadInput, "a sealed report is cut short");
    std::uint32_t n = 0;
    for (int k = 0; k < 4; ++k) n = (n << 8) | static_cast<unsigned char>(rest[static_cast<std::size_t>(k)]);
    rest.remove_prefix(4);
    if (n < crypto_box_SEALBYTES || n > rest.size())
      return fail(ErrorCode::BadInput, "a sealed report is cut short");
    plain.resize(n - crypto_box_SEALBYTES);
    const bool opened =
        crypto_box_seal_open(plain.data(), reinterpret_cast<const unsigned char*>(rest.data()), n,
                             xPublic, xSecret) == 0;
    rest.remove_prefix(n);
    if (!opened) continue;  // another recipient's box
    sodium_memzero(xSecret, sizeof xSecret);
    const std::string payload(plain.begin(), plain.end());
    const auto eol = payload.find('\n');
    if (eol == std::string::npos) return fail(ErrorCode::BadInput, "a sealed report has no name");
    return UnsealedReport{payload.substr(0, eol), payload.substr(eol + 1)};
  }
  sodium_memzero(xSecret, sizeof xSecret);
  return fail(ErrorCode::Refused, "this report was not sealed to this key");
}

}  // namespace tandem::store
