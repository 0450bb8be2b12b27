// tandem config check [FILE]   (default /etc/tandem/tandem.toml)
// Reads and validates the configuration; prints every problem with its line and key.

#include <cstdio>
#include <string>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "config/config.hpp"

namespace tandem::cli {

int runConfig(std::span<const std::string_view> argv) {
  CommandLine line("config", "The configuration file.");
  CommandLine& check = line.subcommand("check", "validates the configuration");
  std::optional<std::string> file;
  check.positional("FILE", file, "the configuration (default /etc/tandem/tandem.toml)")
      .notes("Exit 0 when it is good, 2 with every problem as FILE:LINE: KEY: reason.");
  line.requireSubcommand();
  if (auto exit = line.parse(argv)) return *exit;
  const std::string path = file.value_or(std::string(config::kDefaultConfigPath));
  auto cfg = config::loadConfig(path, true);
  if (!cfg) {
    std::fprintf(stderr, "%s\n", cfg.error().message.c_str());
    return kExitBadInput;
  }
  std::printf("%s: ok (%zu sensors, screen %s)\n", path.c_str(), cfg->sensors.size(),
              config::screenKindName(cfg->screen.kind));
  return kExitOk;
}

}  // namespace tandem::cli
