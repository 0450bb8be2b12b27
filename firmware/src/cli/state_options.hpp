#pragma once
// The options every command that touches the box's state takes: --state DIR (default
// /var/lib/tandem) and --config FILE (default /etc/tandem/tandem.toml), and the trusted keys of
// routine bundles (import.trusted_keys in the configuration, plus any --trusted-key FILE).

#include <string>
#include <string_view>
#include <vector>

#include "bundle/keys.hpp"
#include "cli/args.hpp"
#include "core/result.hpp"

namespace tandem::cli {

struct StatePaths {
  std::string stateDir;
  std::string configPath;
  bool configNamed = false;  // --config given: a missing file is then an error
};

StatePaths statePaths(const Args& args);
// The public keys trusted for imports: every --trusted-key FILE, and the configuration's
// import.trusted_keys.
Result<std::vector<bundle::PublicKeyBytes>> trustedKeys(const Args& args, const StatePaths& paths);

// Prints "tandem NAME: message" to standard error.
void complain(std::string_view command, std::string_view message);

}  // namespace tandem::cli
