#pragma once
// Runs the command that a list names: `tandem NAME ARGS...` and `tandem eval NAME ARGS...`.
// `--help` (or `help`) lists the commands, `help NAME` is `NAME --help`; an unknown name is a
// usage error.

#include <span>
#include <string_view>

#include "cli/command.hpp"

namespace tandem::cli {

// path: the words before NAME ("tandem", "tandem eval").
int dispatch(std::string_view path, std::span<const Command> list,
             std::span<const std::string_view> args);

}  // namespace tandem::cli
