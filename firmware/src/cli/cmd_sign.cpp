// tandem sign --secret FILE --out DIR ROUTINE...
// A signed routine bundle (SPEC §9): the routines, a manifest of their versions and SHA-256s, and
// the manifest's Ed25519 signature, written into DIR (e.g. a stick's tandem/routines).

#include <array>
#include <cstdio>

#include "bundle/bundle_sign.hpp"
#include "bundle/routine_check.hpp"
#include "cli/args.hpp"
#include "cli/command.hpp"
#include "cli/data_options.hpp"
#include "core/routine_file.hpp"

namespace tandem::cli {
namespace {
constexpr std::string_view kUsage =
    "usage: tandem sign --secret FILE --out DIR ROUTINE...\n"
    "Validates each routine file, copies it into DIR, lists it in DIR/manifest with its version,\n"
    "size and SHA-256, and signs the manifest (DIR/manifest.sig). Put the bundle in the stick's\n"
    "tandem/routines folder.\n";
}  // namespace

int runSign(std::span<const std::string_view> argv) {
  static constexpr std::array<std::string_view, 2> kValues = {"secret", "out"};
  static constexpr std::array<std::string_view, 1> kFlags = {"help"};
  auto args = Args::parse(argv, kValues, kFlags);
  if (args && args->flag("help")) {
    std::fputs(kUsage.data(), stdout);
    return kExitOk;
  }
  if (!args || !args->value("secret") || !args->value("out") || args->positionals().empty()) {
    complain("sign", args ? "--secret FILE, --out DIR and at least one routine are needed"
                          : args.error().message);
    std::fputs(kUsage.data(), stderr);
    return kExitBadInput;
  }
  auto secret = bundle::loadSecretKey(*args->value("secret"));
  if (!secret) {
    complain("sign", secret.error().message);
    return kExitBadInput;
  }
  auto b = bundle::signBundle(*secret, args->positionals(), *args->value("out"),
                              bundle::routineFileCheck(), kMaxRoutineFileBytes);
  if (!b) {
    complain("sign", b.error().message);
    return b.error().code == ErrorCode::Io ? kExitFailure : kExitBadInput;
  }
  for (const auto& e : b->manifest.routines) {
    std::printf("signed %s (version %u, %llu bytes)\n", e.file.c_str(), e.version,
                static_cast<unsigned long long>(e.bytes));
  }
  std::printf("bundle in %s, key %s\n", args->value("out")->c_str(),
              bundle::toHex(b->manifest.key).c_str());
  return kExitOk;
}

}  // namespace tandem::cli
