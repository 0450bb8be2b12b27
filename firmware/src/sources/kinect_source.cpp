#include "sources/kinect_source.hpp"

namespace tandem::sources {

KinectSource::KinectSource(std::unique_ptr<kinect::KinectSensor> sensor)
    : sensor_(std::move(sensor)) {}

bool KinectSource::take(loop::SensorFrame& out) noexcept {
  if (!sensor_->takeLatest(out.depth)) return false;
  out.timestampUs = out.depth.timestampUs;
  out.sequence = out.depth.sequence;
  // The driver stamps each frame when its last packet completed, on the steady clock
  // (CLOCK_MONOTONIC): the latency starts there, not when the loop looked (up to kPollUs later).
  out.arrivalNs = out.depth.timestampUs * 1000;
  return true;
}

Result<std::vector<std::unique_ptr<loop::FrameSource>>> openKinects(kinect::UsbContext& usb,
                                                                    std::size_t wanted) {
  auto devices = usb.enumerate();
  if (!devices) return std::unexpected(devices.error());
  if (devices->empty()) return fail(ErrorCode::NotFound, "no Kinect v1 camera on the USB bus");
  std::vector<std::unique_ptr<loop::FrameSource>> out;
  for (const auto& d : *devices) {
    if (out.size() == wanted) break;
    auto s = usb.open(d);
    if (!s) return fail(s.error().code, "Kinect on " + d.bus + ": " + s.error().message);
    out.push_back(std::make_unique<KinectSource>(std::move(*s)));
  }
  return out;
}

}  // namespace tandem::sources
