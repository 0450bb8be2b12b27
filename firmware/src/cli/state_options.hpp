#pragma once
// `--config FILE` and `--state DIR`, taken by every command that touches the box's state
// (defaults /etc/tandem/tandem.toml and /var/lib/tandem). --state overrides the file's
// paths.state_dir; a missing default file gives the defaults, a missing named one is an error.

#include <array>
#include <string>
#include <string_view>

#include "cli/args.hpp"
#include "config/config.hpp"

namespace tandem::cli {

// The value options to add to a command's Args::parse list.
inline constexpr std::array<std::string_view, 2> kStateOptionKeys = {"config", "state"};

struct StateOptions {
  std::string configPath;
  config::Config config;  // config.paths.stateDir is the state folder in use
};

Result<StateOptions> loadStateOptions(const Args& args);

// The usage lines of the two options, for a command's --help.
inline constexpr std::string_view kStateOptionsUsage =
    "  --config FILE   the configuration (default /etc/tandem/tandem.toml)\n"
    "  --state DIR     the box's state folder (default /var/lib/tandem, or paths.state_dir)\n";

}  // namespace tandem::cli
