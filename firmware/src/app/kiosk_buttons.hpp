#pragma once
// The kiosk's buttons from the configuration (SPEC §10): GPIO lines, an evdev device's keys, the
// terminal's keys; a backend that cannot open is reported and left out.
// \context the control thread, before the loop starts.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "loop/button_port.hpp"
#include "service/log_queue.hpp"

namespace tandem::app {

using Report = std::function<void(service::LogLevel, const std::string&)>;

std::vector<std::unique_ptr<loop::ButtonPort>> openButtons(const config::InputsConfig& inputs,
                                                           const loop::Clock& clock,
                                                           const Report& report);
// Some configured input can send NEXT (otherwise the idle screen asks nothing).
bool hasNextButton(const config::InputsConfig& inputs);

}  // namespace tandem::app
