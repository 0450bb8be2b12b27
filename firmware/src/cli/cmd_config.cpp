// tandem config check [FILE]   (default /etc/tandem/tandem.toml)
// Reads and validates the configuration; prints every problem with its line and key.

#include <array>
#include <cstdio>
#include <string>

#include "cli/args.hpp"
#include "cli/command.hpp"
#include "config/config.hpp"

namespace tandem::cli {
namespace {

constexpr std::string_view kUsage =
    "usage: tandem config check [FILE]\n"
    "  Validates the configuration (default /etc/tandem/tandem.toml): exit 0 when it is good,\n"
    "  2 with every problem as FILE:LINE: KEY: reason.\n";

}  // namespace

int runConfig(std::span<const std::string_view> argv) {
  static constexpr std::array<std::string_view, 1> kFlags = {"help"};
  auto args = Args::parse(argv, {}, kFlags);
  if (!args) {
    std::fprintf(stderr, "tandem config: %s\n%.*s", args.error().message.c_str(),
                 static_cast<int>(kUsage.size()), kUsage.data());
    return kExitBadInput;
  }
  if (args->flag("help")) {
    std::printf("%.*s", static_cast<int>(kUsage.size()), kUsage.data());
    return kExitOk;
  }
  const auto& pos = args->positionals();
  if (pos.empty() || pos[0] != "check" || pos.size() > 2) {
    std::fprintf(stderr, "%.*s", static_cast<int>(kUsage.size()), kUsage.data());
    return kExitBadInput;
  }
  const std::string path = pos.size() == 2 ? pos[1] : config::kDefaultConfigPath;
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
