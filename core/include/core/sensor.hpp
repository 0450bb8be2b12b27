#pragma once
// The sensor interface every source implements (FrameSource), what it says of itself and the frames
// it hands over.
// \context start()/stop() from the control thread; readyFd(), nextDueUs(), take(), counters(),
// gravity() and identityNow() from the frame loop only: they never block and never allocate.

#include <cstdint>
#include <optional>
#include <string>

#include "core/base/clock.hpp"
#include "core/depth_frame.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace tandem {

struct SensorInfo {
  std::string model;   // e.g. "Kinect v1 (1414)", "virtual"
  std::string serial;
  std::string bus;     // bus path or placement name
};

enum class SensorState : std::uint8_t { Stopped, Streaming, Stalled, Disconnected, Failed };

struct SensorCounters {
  std::uint64_t frames = 0;        // complete frames delivered
  std::uint64_t dropped = 0;       // complete frames replaced before the loop took them, or lost
  std::uint64_t packetErrors = 0;  // bad or missing packets (USB sources)
  std::uint64_t reconnects = 0;
  SensorState state = SensorState::Stopped;
};

enum class SourceLevel : std::uint8_t {
  Depth,     // depth frames in millimetres: body tracking makes the skeleton
  Skeleton,  // ready skeletons (skeleton-level virtual sensor, imported recordings)
};

// One frame as a source hands it over. depth is configured (sized) only for depth-level sources.
struct SensorFrame {
  DepthImage depth;
  Skeleton skeleton;             // in the sensor's frame (skeleton space: x left, y up, z out)
  std::int64_t timestampUs = 0;  // when the sensor took it, on the sensors' common clock
  std::int64_t arrivalNs = 0;    // CLOCK_MONOTONIC when it was complete (latency starts here)
  std::uint32_t sequence = 0;
};

// The one interface of every sensor (SPEC §1 step 1, §3): the libusb Kinect, the virtual Kinect
// at depth or at skeleton level, replay of recordings. The frame loop does not care which: it polls
// readyFd() with its other descriptors (or, for a source without one, wakes at nextDueUs()), takes
// the newest frame, and hands depth frames to body tracking.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual const SensorInfo& info() const = 0;
  virtual SourceLevel level() const noexcept = 0;
  virtual Intrinsics intrinsics() const noexcept = 0;
  virtual Result<void> start() = 0;
  virtual void stop() noexcept = 0;

  // Readable (POLLIN) when a new frame may be taken; -1 when the source has none (nextDueUs()).
  virtual int readyFd() const noexcept = 0;
  // For sources without a descriptor: when to look again (on the loop's clock); kNever otherwise.
  virtual std::int64_t nextDueUs(std::int64_t nowUs) const noexcept {
    (void)nowUs;
    return kNever;
  }
  // Copies the newest frame since the last call into out (its depth sized for intrinsics() when
  // depth-level); false when none arrived. Clears the readiness of readyFd().
  virtual bool take(SensorFrame& out) noexcept = 0;
  virtual SensorCounters counters() const noexcept = 0;
  // Gravity in the sensor's frame (m/s^2), when an accelerometer gives it.
  virtual std::optional<Vec3> gravity() const noexcept { return std::nullopt; }
  // Another sensor came back on this one's port (a replaced Kinect): the calibration does not
  // hold for it until the box is calibrated again, which acknowledges it.
  virtual bool calibrationInvalid() const noexcept { return false; }
  virtual void acknowledgeCalibration() noexcept {}
  // Who is on this port now (SPEC §5: a calibration is stored under the identities of the sensors
  // it was made with): info()'s serial and bus, unless a replug brought another sensor since
  // open. Copied into the caller's strings, which allocate nothing within their capacity.
  virtual void identityNow(std::string& serial, std::string& bus) const noexcept {
    serial.assign(info().serial);
    bus.assign(info().bus);
  }
};

}  // namespace tandem
