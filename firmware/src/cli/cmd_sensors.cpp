// `tandem sensors [--stream SECONDS] [--save-depth FILE.png] [--json]`: lists the attached
// Kinects, streams all of them for a while (through unplug and replug) and reports per device
// frames, drops, packet errors, reconnects, the measured frame rate and the accelerometer.

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/json.hpp"
#include "cli/sensor_survey.hpp"
#include "display/png_writer.hpp"

namespace tandem::cli {

namespace {

std::string depthPath(const std::string& base, std::size_t index) {
  if (index == 0) return base;
  const auto dot = base.rfind('.');
  const std::string suffix = "-" + std::to_string(index + 1);
  return dot == std::string::npos ? base + suffix : base.substr(0, dot) + suffix + base.substr(dot);
}

}  // namespace

int runSensors(std::span<const std::string_view> args) {
  CommandLine line("sensors", "Lists the attached Kinects and streams them for a while.");
  std::optional<std::string> savePath;
  std::optional<double> seconds;
  bool json = false;
  line.number("stream", "SECONDS", seconds,
              "stream every Kinect for SECONDS (0 to 86400; through unplug and replug)", 0, 86400)
      .value("save-depth", "FILE.png", savePath,
             "save a depth frame of each (FILE-2.png for the second, ...)")
      .flag("json", json, "print the report as JSON")
      .notes(
          "Per device: frames, drops, packet errors, reconnects, the measured frame rate and the\n"
          "accelerometer.");
  if (auto exit = line.parse(args)) return *exit;
  const double streamSeconds = seconds.value_or(0.0);

  auto ctx = kinect::UsbContext::create();
  if (!ctx) {
    std::fprintf(stderr, "tandem sensors: %s\n", ctx.error().message.c_str());
    return kExitFailure;
  }
  auto list = (*ctx)->enumerate();
  if (!list) {
    std::fprintf(stderr, "tandem sensors: %s\n", list.error().message.c_str());
    return kExitFailure;
  }
  if (list->empty()) {
    if (json) {
      JsonWriter none;
      none.beginObject().key("devices").beginArray().endArray().endObject();
      std::printf("%s\n", none.str().c_str());
    }
    std::fprintf(stderr,
                 "tandem sensors: no Kinect attached (looked for USB 045e:02ae and 045e:02bf; a "
                 "Kinect needs its 12 V supply to show its camera)\n");
    return kExitFailure;
  }

  std::vector<AttachedKinect> devices;
  bool allOk = true;
  for (const auto& d : *list) {
    AttachedKinect dev;
    dev.desc = d;
    auto s = (*ctx)->open(d);
    if (s) {
      dev.sensor = std::move(*s);
      dev.frame.configure(dev.sensor->intrinsics());
    } else {
      dev.error = s.error().message;
      allOk = false;
    }
    devices.push_back(std::move(dev));
  }
  if (!json) {
    std::printf("%zu Kinect%s attached:\n", devices.size(), devices.size() == 1 ? "" : "s");
    for (const auto& d : devices) {
      std::printf("  %s  serial %s  bus %s  controller %s  motor %s\n",
                  kinect::modelName(d.desc.model),
                  d.desc.serial.empty() ? "?" : d.desc.serial.c_str(), d.desc.bus.c_str(),
                  d.desc.controller.c_str(), d.desc.hasMotor ? d.desc.motorBus.c_str() : "none");
      if (!d.error.empty()) std::printf("    cannot open: %s\n", d.error.c_str());
    }
  }

  // Stream: for the given time, or (only --save-depth) until one frame per device, at most 5 s.
  const bool stream = streamSeconds > 0.0 || savePath.has_value();
  double streamedSeconds = 0.0;
  if (stream) {
    streamedSeconds = streamDevices(devices, streamSeconds, allOk);
  }

  if (savePath) {
    for (std::size_t i = 0; i < devices.size(); ++i) {
      auto& d = devices[i];
      if (!d.haveFrame) {
        std::fprintf(stderr, "tandem sensors: no depth frame from %s to save\n",
                     d.desc.bus.c_str());
        allOk = false;
        continue;
      }
      const auto path = depthPath(*savePath, i);
      const display::Size size{d.frame.intrinsics.width, d.frame.intrinsics.height};
      if (auto r = display::writePngGray16(path, size, d.frame.millimetres); !r) {
        std::fprintf(stderr, "tandem sensors: %s\n", r.error().message.c_str());
        allOk = false;
      } else {
        d.saved = true;
        if (!json)
          std::printf("saved depth of %s (16-bit mm) to %s\n", d.desc.bus.c_str(), path.c_str());
      }
    }
  }

  printDeviceReport(devices, streamedSeconds, stream, json);
  return allOk ? kExitOk : kExitFailure;
}

}  // namespace tandem::cli
