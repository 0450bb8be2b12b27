#pragma once
// What the data commands (users, export, import) share beyond --config and --state: the keys
// trusted for routine bundles, and one way of complaining.

#include <string>
#include <string_view>
#include <vector>

#include "bundle/keys.hpp"
#include "cli/state_options.hpp"

namespace tandem::cli {

// The public keys trusted for imports: the configuration's import.trusted_keys, then every
// --trusted-key FILE given.
Result<std::vector<bundle::PublicKeyBytes>> trustedKeys(const std::vector<std::string>& given,
                                                        const StateOptions& o);

// Prints "tandem NAME: message" to standard error.
void complain(std::string_view command, std::string_view message);

}  // namespace tandem::cli
