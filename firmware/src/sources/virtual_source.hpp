#pragma once
// The virtual Kinect as a frame source (SPEC §3.2), at depth level (millimetre frames for body
// tracking) or at skeleton level (the SDK-like skeleton, bypassing tracking). Rendering a frame
// takes milliseconds, so it runs on this source's own thread, woken at each frame's due time on
// the loop's clock; the finished frame goes through a latest-value slot and an eventfd, and the
// loop never waits for it. setPresent(false) makes the sensor vanish (no frames, Disconnected)
// and setPresent(true) brings it back, as an unplug and replug would. replaceWith() puts another
// virtual Kinect on its port, as the Kinect driver reports a replug of another sensor: info()
// stays the identity at open, identityNow() names the newcomer and calibrationInvalid() holds
// until the box is calibrated again.
// \context constructor, start(), stop() from the control thread; setPresent() and replaceWith()
// from any thread; the FrameSource calls from the loop thread.

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/sensor.hpp"
#include "loop/clock.hpp"
#include "loop/latest_slot.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::sources {

class VirtualSource final : public FrameSource {
 public:
  VirtualSource(const virt::VirtualRoom& room, const virt::VirtualKinectOptions& options,
                SourceLevel level, loop::Clock& clock);
  ~VirtualSource() override;
  VirtualSource(const VirtualSource&) = delete;
  VirtualSource& operator=(const VirtualSource&) = delete;

  const SensorInfo& info() const override { return kinect_.info(); }
  SourceLevel level() const noexcept override { return level_; }
  Intrinsics intrinsics() const noexcept override { return kinect_.intrinsics(); }
  Result<void> start() override;
  void stop() noexcept override;
  int readyFd() const noexcept override { return eventFd_; }
  bool take(SensorFrame& out) noexcept override;
  SensorCounters counters() const noexcept override;
  std::optional<Vec3> gravity() const noexcept override { return gravity_; }
  bool calibrationInvalid() const noexcept override { return replaced_.load(); }
  void acknowledgeCalibration() noexcept override { replaced_.store(false); }
  void identityNow(std::string& serial, std::string& bus) const noexcept override;

  void setPresent(bool present) noexcept;
  bool present() const noexcept { return present_.load(); }
  void replaceWith(const std::string& serial);

 private:
  void run(int token) noexcept;

  virt::VirtualKinect kinect_;  // producer thread only, once started
  SourceLevel level_;
  loop::Clock& clock_;
  std::optional<Vec3> gravity_;
  loop::LatestSlot<SensorFrame> slot_;
  int eventFd_ = -1;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> present_{true};
  std::atomic<bool> replaced_{false};
  mutable std::mutex identityMutex_;
  std::string serialNow_;  // under identityMutex_
  std::atomic<std::uint64_t> frames_{0}, dropped_{0}, reconnects_{0};
  std::atomic<SensorState> state_{SensorState::Stopped};
};

}  // namespace tandem::sources
