#include "cli/sensor_survey.hpp"

#include <chrono>
#include <cstdio>
#include <optional>
#include <thread>

#include "cli/json.hpp"
#include "core/base/clock.hpp"

namespace tandem::cli {

namespace {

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

}  // namespace

double streamDevices(std::vector<AttachedKinect>& devices, double seconds, bool& ok) {
  for (auto& d : devices) {
    if (!d.sensor) continue;
    if (auto r = d.sensor->start(); !r) {
      d.error = r.error().message;
      ok = false;
    }
  }
  const auto t0 = monotonicNow();
  const auto limit =
      seconds > 0.0 ? std::chrono::duration<double>(seconds) : std::chrono::duration<double>(5.0);
  for (;;) {
    bool allHaveFrame = true;
    for (auto& d : devices) {
      if (!d.sensor) continue;
      if (d.sensor->takeLatest(d.frame)) d.haveFrame = true;
      allHaveFrame = allHaveFrame && (d.haveFrame || !d.error.empty());
    }
    const auto elapsed = monotonicNow() - t0;
    if (elapsed >= limit) break;
    if (seconds <= 0.0 && allHaveFrame) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const double streamed = std::chrono::duration<double>(monotonicNow() - t0).count();
  for (auto& d : devices) {
    if (d.sensor) d.sensor->stop();
  }
  return streamed;
}

void printDeviceReport(const std::vector<AttachedKinect>& devices, double streamedSeconds, bool streamed,
                       bool json) {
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
      // What the accelerometer reads (m/s^2): the specific force, minus gravity, so +y at rest.
      j.key("accel");
      if (g) {
        j.beginArray();
        for (int k = 0; k < 3; ++k) j.value(0.0 - static_cast<double>((*g)[k]), 3);  // no -0
        j.endArray();
      } else {
        j.null();
      }
      j.key("state").value(stateName(c.state));
      if (!d.error.empty()) j.key("error").value(d.error);
      j.endObject();
    } else if (streamed) {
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
}

}  // namespace tandem::cli
