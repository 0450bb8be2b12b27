// `tandem kiosk [--config FILE] [--state DIR]`: the service (SPEC §10). Reads the configuration
// and runs the kiosk (app/kiosk_service.hpp) until SIGTERM or SIGINT. Startup failures exit 1
// with the reason in the journal; the service manager restarts it.

#include <cstdio>

#include "app/kiosk_service.hpp"
#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/state_options.hpp"

namespace tandem::cli {

int runKiosk(std::span<const std::string_view> args) {
  CommandLine line("kiosk", "The kiosk service: sensors, buttons, screen, until SIGTERM.");
  StateArgs state;
  addStateOptions(line, state);
  if (auto exit = line.parse(args)) return *exit;
  auto opts = loadStateOptions(state);
  if (!opts) {
    std::fprintf(stderr, "tandem kiosk: %s\n", opts.error().message.c_str());
    return kExitBadInput;
  }
  return app::runKioskService(opts->config) ? kExitOk : kExitFailure;
}

}  // namespace tandem::cli
