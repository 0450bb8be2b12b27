#pragma once
// The kiosk service (SPEC §10): from the configuration, the routine library, the sensors, the
// screen, the buttons, the session database and the roster, real time where configured, and the
// frame loop run until SIGTERM or SIGINT; systemd is told it is ready and its watchdog is fed only
// while frames reach the screen. Everything is told to the journal.
// \context the calling thread becomes the loop's thread; SIGTERM and SIGINT are blocked for every
// thread the service starts.

#include "config/config.hpp"
#include "core/result.hpp"

namespace tandem::app {

// Runs until SIGTERM or SIGINT. A startup failure returns its reason (already in the journal).
Result<void> runKioskService(const config::Config& config);

}  // namespace tandem::app
