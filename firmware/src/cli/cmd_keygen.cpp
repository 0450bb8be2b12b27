// tandem keygen --secret FILE --public FILE
// An Ed25519 key pair for signing routine bundles (SPEC §9), on the technician's laptop.

#include <cstdio>
#include <filesystem>

#include "bundle/keys.hpp"
#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/data_options.hpp"
#include "io/atomic_file.hpp"
#include "io/sha256.hpp"

namespace tandem::cli {
namespace {
Result<void> writeNew(const std::string& path, const std::string& text, bool secret) {
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::symlink_status(path, ec))) {
    return fail(ErrorCode::InvalidArgument, path + " exists; not overwritten");
  }
  const std::filesystem::path p(path);
  const std::string parent = p.has_parent_path() ? p.parent_path().string() : ".";
  auto dir = io::DirFd::open(parent);
  if (!dir) return std::unexpected(dir.error());
  return io::writeFileAtomically(*dir, p.filename().string(), text, secret);
}
}  // namespace

int runKeygen(std::span<const std::string_view> argv) {
  CommandLine line("keygen", "An Ed25519 key pair for signing routine bundles.");
  std::string secretPath, publicPath;
  line.requiredValue("secret", "FILE", secretPath,
                     "the secret key (mode 0600; keep it on the laptop that signs)")
      .requiredValue("public", "FILE", publicPath,
                     "the public key (copy it to the box and list it in import.trusted_keys)")
      .notes("Existing files are never overwritten.");
  if (auto exit = line.parse(argv)) return *exit;
  auto kp = bundle::generateKeyPair();
  if (!kp) {
    complain("keygen", kp.error().message);
    return kExitFailure;
  }
  if (std::filesystem::exists(publicPath)) {
    complain("keygen", publicPath + " exists; not overwritten");
    return kExitBadInput;
  }
  if (auto w = writeNew(secretPath, bundle::encodeSecretKey(kp->secretKey), true); !w) {
    complain("keygen", w.error().message);
    return w.error().code == ErrorCode::InvalidArgument ? kExitBadInput : kExitFailure;
  }
  if (auto w = writeNew(publicPath, bundle::encodePublicKey(kp->publicKey), false); !w) {
    complain("keygen", w.error().message);
    return kExitFailure;
  }
  std::printf("secret key: %s (keep it private)\npublic key: %s (%s)\n", secretPath.c_str(),
              publicPath.c_str(), io::toHex(kp->publicKey).c_str());
  return kExitOk;
}

}  // namespace tandem::cli
