#include "cli/state_options.hpp"

namespace tandem::cli {

void addStateOptions(CommandLine& line, StateArgs& into) {
  line.value("config", "FILE", into.config, "the configuration (default /etc/tandem/tandem.toml)")
      .value("state", "DIR", into.state,
             "the box's state folder (default /var/lib/tandem, or paths.state_dir)");
}

Result<StateOptions> loadStateOptions(const StateArgs& args) {
  StateOptions o;
  o.configPath = args.config ? *args.config : std::string(config::kDefaultConfigPath);
  auto cfg = config::loadConfig(o.configPath, args.config.has_value());
  if (!cfg) return std::unexpected(cfg.error());
  o.config = std::move(*cfg);
  if (args.state) {
    if (args.state->empty()) return fail(ErrorCode::InvalidArgument, "--state needs a folder");
    o.config.paths.stateDir = *args.state;
  }
  return o;
}

}  // namespace tandem::cli
