// tandem sign --secret FILE --out DIR ROUTINE...
// A signed routine bundle (SPEC §9): the routines, a manifest of their versions and SHA-256s, and
// the manifest's Ed25519 signature, written into DIR (e.g. a stick's tandem/routines).

#include <cstdio>

#include "bundle/bundle_sign.hpp"
#include "bundle/routine_check.hpp"
#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/data_options.hpp"
#include "core/routine_file.hpp"
#include "io/sha256.hpp"

namespace tandem::cli {
int runSign(std::span<const std::string_view> argv) {
  CommandLine line("sign", "A signed routine bundle, for a stick's tandem/routines folder.");
  std::string secretPath, out;
  std::vector<std::string> routineFiles;
  line.requiredValue("secret", "FILE", secretPath, "the secret key (tandem keygen)")
      .requiredValue("out", "DIR", out, "the bundle's folder")
      .positionals("ROUTINE", routineFiles, "the routine files", true)
      .notes(
          "Validates each routine file, copies it into DIR, lists it in DIR/manifest with its\n"
          "version, size and SHA-256, and signs the manifest (DIR/manifest.sig).");
  if (auto exit = line.parse(argv)) return *exit;
  auto secret = bundle::loadSecretKey(secretPath);
  if (!secret) {
    complain("sign", secret.error().message);
    return kExitBadInput;
  }
  auto b = bundle::signBundle(*secret, routineFiles, out, bundle::routineFileCheck(),
                              kMaxRoutineFileBytes);
  if (!b) {
    complain("sign", b.error().message);
    return b.error().code == ErrorCode::Io ? kExitFailure : kExitBadInput;
  }
  for (const auto& e : b->manifest.routines) {
    std::printf("signed %s (version %u, %llu bytes)\n", e.file.c_str(), e.version,
                static_cast<unsigned long long>(e.bytes));
  }
  std::printf("bundle in %s, key %s\n", out.c_str(), io::toHex(b->manifest.key).c_str());
  return kExitOk;
}

}  // namespace tandem::cli
