#include "app/kiosk_buttons.hpp"

#include "input/button_inputs.hpp"

namespace tandem::app {

std::vector<std::unique_ptr<loop::ButtonPort>> openButtons(const config::InputsConfig& inputs,
                                                           const loop::Clock& clock,
                                                           const Report& report) {
  const config::GpioConfig& gpio = inputs.gpio;
  const ButtonTiming timing{gpio.debounceMs * 1000LL, gpio.longPressMs * 1000LL};
  std::vector<std::unique_ptr<loop::ButtonPort>> buttons;
  if (gpio.enabled) {
    input::GpioOptions g;
    g.chip = gpio.chip;
    g.activeLow = gpio.activeLow;
    if (gpio.startLine >= 0)
      g.lines.push_back({Button::Start, static_cast<unsigned>(gpio.startLine)});
    if (gpio.calibrateLine >= 0)
      g.lines.push_back({Button::Calibrate, static_cast<unsigned>(gpio.calibrateLine)});
    if (gpio.nextLine >= 0) g.lines.push_back({Button::Next, static_cast<unsigned>(gpio.nextLine)});
    auto in = input::openGpioButtons(g);
    if (in)
      buttons.push_back(std::make_unique<loop::ButtonPort>(std::move(*in), timing, clock));
    else
      report(service::LogLevel::Warning, "GPIO buttons: " + in.error().message);
  }
  const config::EvdevConfig& evdev = inputs.evdev;
  if (!evdev.device.empty()) {
    input::EvdevOptions e;
    e.device = evdev.device;
    e.keys = {{Button::Start, evdev.startKey},
              {Button::Calibrate, evdev.calibrateKey},
              {Button::Next, evdev.nextKey}};
    auto in = input::openEvdevButtons(e);
    if (in)
      buttons.push_back(std::make_unique<loop::ButtonPort>(std::move(*in), timing, clock));
    else
      report(service::LogLevel::Warning, "evdev keys: " + in.error().message);
  }
  if (inputs.stdinKeys)
    buttons.push_back(
        std::make_unique<loop::ButtonPort>(input::stdinButtons(0, timing), timing, clock));
  if (buttons.empty())
    report(service::LogLevel::Warning, "no button works: the kiosk cannot be started by anyone");
  return buttons;
}

bool hasNextButton(const config::InputsConfig& inputs) {
  return (inputs.gpio.enabled && inputs.gpio.nextLine >= 0) || !inputs.evdev.device.empty() ||
         inputs.stdinKeys;
}

}  // namespace tandem::app
