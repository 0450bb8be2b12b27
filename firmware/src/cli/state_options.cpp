#include "cli/state_options.hpp"

namespace tandem::cli {

Result<StateOptions> loadStateOptions(const Args& args) {
  StateOptions o;
  const auto named = args.value("config");
  o.configPath = named ? *named : std::string(config::kDefaultConfigPath);
  auto cfg = config::loadConfig(o.configPath, named.has_value());
  if (!cfg) return std::unexpected(cfg.error());
  o.config = std::move(*cfg);
  if (auto state = args.value("state")) {
    if (state->empty()) return fail(ErrorCode::InvalidArgument, "--state needs a folder");
    o.config.paths.stateDir = *state;
  }
  return o;
}

}  // namespace tandem::cli
