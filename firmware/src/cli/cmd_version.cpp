#include <cstdio>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "firmware/version.hpp"

namespace tandem::cli {

int runVersion(std::span<const std::string_view> args) {
  CommandLine line("version", "Prints the firmware version.");
  if (auto exit = line.parse(args)) return *exit;
  std::printf("tandem %s\n", kVersion);
  return kExitOk;
}

}  // namespace tandem::cli
