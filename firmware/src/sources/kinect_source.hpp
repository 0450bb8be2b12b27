#pragma once
// A Kinect v1 on the project's libusb driver as a frame source (SPEC §3.1), depth level. The
// driver hands frames from its event thread through its own triple buffer and offers no
// descriptor, so the loop looks every kPollUs (about 1/16 of a frame period: a frame waits at
// most that long, far below the latency budget, at the cost of a cheap non-blocking check).
// \context as FrameSource.

#include <memory>
#include <vector>

#include "kinect/usb.hpp"
#include "loop/frame_source.hpp"

namespace tandem::sources {

class KinectSource final : public loop::FrameSource {
 public:
  static constexpr std::int64_t kPollUs = 2'000;

  explicit KinectSource(std::unique_ptr<kinect::KinectSensor> sensor);

  const SensorInfo& info() const override { return sensor_->info(); }
  loop::SourceLevel level() const noexcept override { return loop::SourceLevel::Depth; }
  Intrinsics intrinsics() const noexcept override { return sensor_->intrinsics(); }
  Result<void> start() override { return sensor_->start(); }
  void stop() noexcept override { sensor_->stop(); }
  int readyFd() const noexcept override { return -1; }
  std::int64_t nextDueUs(std::int64_t nowUs) const noexcept override { return nowUs + kPollUs; }
  bool take(loop::SensorFrame& out) noexcept override;
  SensorCounters counters() const noexcept override { return sensor_->counters(); }
  std::optional<Vec3> gravity() const noexcept override { return sensor_->gravity(); }
  bool calibrationInvalid() const noexcept override { return sensor_->calibrationInvalid(); }
  void acknowledgeCalibration() noexcept override { sensor_->acknowledgeReplacement(); }

 private:
  std::unique_ptr<kinect::KinectSensor> sensor_;
};

// Every attached Kinect camera, opened, in the order the bus lists them (the first is the main
// sensor). Errors name the cause (permission and the udev rule, busy, no device).
Result<std::vector<std::unique_ptr<loop::FrameSource>>> openKinects(kinect::UsbContext& usb,
                                                                    std::size_t wanted);

}  // namespace tandem::sources
