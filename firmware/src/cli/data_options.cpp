#include "cli/data_options.hpp"

#include <cstdio>

namespace tandem::cli {

Result<std::vector<bundle::PublicKeyBytes>> trustedKeys(const std::vector<std::string>& given,
                                                        const StateOptions& o) {
  std::vector<std::string> files = o.config.import.trustedKeys;
  for (const std::string& f : given) files.push_back(f);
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
