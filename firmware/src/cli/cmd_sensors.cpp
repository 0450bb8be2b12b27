// `tandem sensors [--stream SECONDS] [--save-depth FILE.png] [--json]`: lists the attached
// Kinects, streams all of them for a while (through unplug and replug) and reports per device
// frames, drops, packet errors, reconnects, the measured frame rate and the accelerometer.

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "cli/command.hpp"
#include "cli/command_line.hpp"
#include "cli/json.hpp"
#include "cli/number.hpp"
#include "display/png_writer.hpp"
#include "kinect/usb.hpp"

namespace tandem::cli {

namespace {

using Clock = std::chrono::steady_clock;

const char* stateName(SensorState s) {
  switch (s) {
    case SensorState::Stopped:
      return "stopped";
    case SensorState::Streaming:
      return "streaming";
    case SensorState::Stalled:
      return "stalled";
    case SensorState::Disconnected:
      return "disconnected";
    case SensorState::Failed:
      return "failed";
  }
  return "?";
}

std::string depthPath(const std::string& base, std::size_t index) {
  if (index == 0) return base;
  const auto dot = base.rfind('.');
  const std::string suffix = "-" + std::to_string(index + 1);
  return dot == std::string::npos ? base + suffix : base.substr(0, dot) + suffix + base.substr(dot);
}

struct Device {
  kinect::DeviceDescription desc;
  std::unique_ptr<kinect::KinectSensor> sensor;
  std::string error;
  DepthImage frame;
  bool haveFrame = false;
  bool saved = false;
};

}  // namespace

int runSensors(std::span<const std::string_view> args) {
  CommandLine line("sensors", "Lists the attached Kinects and streams them for a while.");
  std::optional<std::string> streamText, savePath;
  bool json = false;
  line.value("stream", "SECONDS", streamText,
             "stream every Kinect for SECONDS (0 to 86400; through unplug and replug)")
      .value("save-depth", "FILE.png", savePath,
             "save a depth frame of each (FILE-2.png for the second, ...)")
      .flag("json", json, "print the report as JSON")
      .notes(
          "Per device: frames, drops, packet errors, reconnects, the measured frame rate and the\n"
          "accelerometer.");
  if (auto exit = line.parse(args)) return *exit;
  double seconds = 0.0;
  if (auto& s = streamText) {
    auto n = parseNumber(*s, "--stream");
    if (!n || *n < 0.0 || *n > 86400.0)
      return line.usageError("--stream takes seconds, 0 to 86400");
    seconds = *n;
  }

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

  std::vector<Device> devices;
  bool allOk = true;
  for (const auto& d : *list) {
    Device dev;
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
  const bool stream = seconds > 0.0 || savePath.has_value();
  double streamedSeconds = 0.0;
  if (stream) {
    for (auto& d : devices) {
      if (!d.sensor) continue;
      if (auto r = d.sensor->start(); !r) {
        d.error = r.error().message;
        allOk = false;
      }
    }
    const auto t0 = Clock::now();
    const auto limit =
        seconds > 0.0 ? std::chrono::duration<double>(seconds) : std::chrono::duration<double>(5.0);
    for (;;) {
      bool allHaveFrame = true;
      for (auto& d : devices) {
        if (!d.sensor) continue;
        if (d.sensor->takeLatest(d.frame)) d.haveFrame = true;
        allHaveFrame = allHaveFrame && (d.haveFrame || !d.error.empty());
      }
      const auto elapsed = Clock::now() - t0;
      if (elapsed >= limit) break;
      if (seconds <= 0.0 && allHaveFrame) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    streamedSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    for (auto& d : devices) {
      if (d.sensor) d.sensor->stop();
    }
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

  // Report.
  JsonWriter j;
  j.beginObject().key("devices").beginArray();
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const auto& d = devices[i];
    const SensorCounters c = d.sensor ? d.sensor->counters() : SensorCounters{};
    const double fps =
        streamedSeconds > 0.0 ? static_cast<double>(c.frames) / streamedSeconds : 0.0;
    std::optional<Vec3> g = d.sensor ? d.sensor->gravity() : std::nullopt;
    if (!g && d.sensor && d.desc.hasMotor) {
      if (d.sensor->readMotorState()) g = d.sensor->gravity();
    }
    if (json) {
      j.beginObject();
      j.key("model").value(kinect::modelName(d.desc.model));
      j.key("serial").value(d.desc.serial);
      j.key("bus").value(d.desc.bus);
      j.key("controller").value(d.desc.controller);
      j.key("frames").value(static_cast<std::size_t>(c.frames));
      j.key("dropped").value(static_cast<std::size_t>(c.dropped));
      j.key("packet_errors").value(static_cast<std::size_t>(c.packetErrors));
      j.key("reconnects").value(static_cast<std::size_t>(c.reconnects));
      j.key("fps").value(fps, 2);
      j.key("accel");
      if (g) {
        j.beginArray();
        for (int k = 0; k < 3; ++k) j.value(static_cast<double>((*g)[k]), 3);
        j.endArray();
      } else {
        j.null();
      }
      j.key("state").value(stateName(c.state));
      if (!d.error.empty()) j.key("error").value(d.error);
      j.endObject();
    } else if (stream) {
      std::printf(
          "%s: %llu frames, %llu dropped, %llu packet errors, %llu reconnects, %.2f fps, %s\n",
          d.desc.bus.c_str(), static_cast<unsigned long long>(c.frames),
          static_cast<unsigned long long>(c.dropped),
          static_cast<unsigned long long>(c.packetErrors),
          static_cast<unsigned long long>(c.reconnects), fps, stateName(c.state));
      if (g) {
        std::printf("  gravity %.2f %.2f %.2f m/s^2\n", static_cast<double>(g->x()),
                    static_cast<double>(g->y()), static_cast<double>(g->z()));
      }
      if (!d.error.empty()) std::printf("  error: %s\n", d.error.c_str());
      if (d.sensor && !d.sensor->lastFault().empty()) {
        std::printf("  last fault: %s\n", d.sensor->lastFault().c_str());
      }
    }
  }
  j.endArray().endObject();
  if (json) std::printf("%s\n", j.str().c_str());
  return allOk ? kExitOk : kExitFailure;
}

}  // namespace tandem::cli
