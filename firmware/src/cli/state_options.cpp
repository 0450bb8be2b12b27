#include "cli/state_options.hpp"

#include <cstdio>

#include "config/config.hpp"

namespace tandem::cli {

StatePaths statePaths(const Args& args) {
  StatePaths p;
  p.configNamed = args.value("config").has_value();
  p.configPath = args.value("config").value_or(config::kDefaultConfigPath);
  p.stateDir = args.value("state").value_or(config::kDefaultStateDir);
  return p;
}

Result<std::vector<bundle::PublicKeyBytes>> trustedKeys(const Args& args, const StatePaths& paths) {
  std::vector<std::string> files = args.values("trusted-key");
  (void)paths;  // import.trusted_keys joins here when the configuration reader lands
  std::vector<bundle::PublicKeyBytes> keys;
  for (const std::string& f : files) {
    auto k = bundle::loadPublicKey(f);
    if (!k) return std::unexpected(k.error());
    keys.push_back(*k);
  }
  return keys;
}

void complain(std::string_view command, std::string_view message) {
  std::fprintf(stderr, "tandem %.*s: %.*s\n", static_cast<int>(command.size()), command.data(),
               static_cast<int>(message.size()), message.data());
}

}  // namespace tandem::cli
