#include "bundle/keys.hpp"

#include <sodium.h>

#include "io/atomic_file.hpp"
#include "io/sha256.hpp"

namespace tandem::bundle {
namespace {

constexpr std::string_view kPublicTag = "tandem-ed25519-public ";
constexpr std::string_view kSecretTag = "tandem-ed25519-secret ";

template <std::size_t N>
Result<std::array<std::uint8_t, N>> decodeKey(std::string_view text, std::string_view tag,
                                              std::string_view what) {
  if (text.ends_with('\n')) text.remove_suffix(1);
  std::array<std::uint8_t, N> k{};
  if (!text.starts_with(tag) || !io::fromHex(text.substr(tag.size()), k)) {
    return fail(ErrorCode::BadInput, "not a " + std::string(what) + " key file (expected \"" +
                                         std::string(tag) + "\" and " + std::to_string(2 * N) +
                                         " hex digits)");
  }
  return k;
}

}  // namespace

bool cryptoReady() {
  static const bool ready = sodium_init() >= 0;
  return ready;
}

Result<KeyPair> generateKeyPair() {
  if (!cryptoReady()) return fail(ErrorCode::Unsupported, "libsodium cannot start");
  KeyPair kp;
  crypto_sign_keypair(kp.publicKey.data(), kp.secretKey.data());
  return kp;
}

std::string encodePublicKey(const PublicKeyBytes& k) {
  return std::string(kPublicTag) + io::toHex(k) + "\n";
}
std::string encodeSecretKey(const SecretKeyBytes& k) {
  return std::string(kSecretTag) + io::toHex(k) + "\n";
}
Result<PublicKeyBytes> decodePublicKey(std::string_view text) {
  return decodeKey<32>(text, kPublicTag, "public");
}
Result<SecretKeyBytes> decodeSecretKey(std::string_view text) {
  return decodeKey<64>(text, kSecretTag, "secret");
}

Result<PublicKeyBytes> loadPublicKey(const std::string& path) {
  auto text = io::readWholeFile(path, 4096);
  if (!text) return std::unexpected(text.error());
  auto k = decodePublicKey(*text);
  if (!k) return fail(k.error().code, path + ": " + k.error().message);
  return k;
}

Result<SecretKeyBytes> loadSecretKey(const std::string& path) {
  auto text = io::readWholeFile(path, 4096);
  if (!text) return std::unexpected(text.error());
  auto k = decodeSecretKey(*text);
  if (!k) return fail(k.error().code, path + ": " + k.error().message);
  return k;
}

PublicKeyBytes publicKeyOf(const SecretKeyBytes& k) {
  PublicKeyBytes p{};
  crypto_sign_ed25519_sk_to_pk(p.data(), k.data());
  return p;
}

SignatureBytes signDetached(std::string_view message, const SecretKeyBytes& k) {
  cryptoReady();
  SignatureBytes s{};
  crypto_sign_detached(s.data(), nullptr, reinterpret_cast<const unsigned char*>(message.data()),
                       message.size(), k.data());
  return s;
}

bool verifyDetached(std::string_view message, const SignatureBytes& s, const PublicKeyBytes& k) {
  if (!cryptoReady()) return false;
  return crypto_sign_verify_detached(s.data(),
                                     reinterpret_cast<const unsigned char*>(message.data()),
                                     message.size(), k.data()) == 0;
}

}  // namespace tandem::bundle
