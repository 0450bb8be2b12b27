#pragma once
// `--config FILE` and `--state DIR`, taken by every command that touches the box's state
// (defaults /etc/tandem/tandem.toml and /var/lib/tandem). --state overrides the file's
// paths.state_dir; a missing default file gives the defaults, a missing named one is an error.

#include <optional>
#include <string>

#include "cli/command_line.hpp"
#include "config/config.hpp"

namespace tandem::cli {

// The two options as given on the command line.
struct StateArgs {
  std::optional<std::string> config;
  std::optional<std::string> state;
};

// Declares --config FILE and --state DIR on a command.
void addStateOptions(CommandLine& line, StateArgs& into);

struct StateOptions {
  std::string configPath;
  config::Config config;  // config.paths.stateDir is the state folder in use
};

Result<StateOptions> loadStateOptions(const StateArgs& args);

}  // namespace tandem::cli
