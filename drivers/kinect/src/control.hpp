#pragma once
// Camera control transfers (facts §2): "GM" commands and their "RB" replies on endpoint 0, the
// register writes and the depth parameters read at open and after each replug.

#include <chrono>
#include <cstdint>
#include <span>
#include <string>

#include "core/result.hpp"
#include "kinect/protocol.hpp"
#include "usb_internal.hpp"

namespace tandem::kinect::detail {

// One camera's control channel. \context the caller serialises calls (the sensor's control lock):
// the tag counter is shared by every command.
class CameraControl {
 public:
  void bind(libusb_device_handle* h, std::string bus, std::chrono::milliseconds timeout) {
    h_ = h;
    bus_ = std::move(bus);
    timeout_ = timeout;
  }
  void unbind() noexcept { h_ = nullptr; }

  // Sends a command and returns the reply payload's size (status word included); copies as much
  // of it as fits into payloadOut.
  Result<std::size_t> command(Opcode op, std::span<const std::uint16_t> words,
                              std::span<std::byte> payloadOut);
  Result<void> writeRegister(std::uint16_t reg, std::uint16_t value);
  Result<std::uint16_t> readRegister(std::uint16_t reg);

  struct DepthParameters {
    ZeroPlaneParams zeroPlane;
    bool fallback = false;  // the device did not tell: the ROS fit is used (facts §4.2)
  };
  DepthParameters readDepthParameters();

 private:
  libusb_device_handle* h_ = nullptr;
  std::string bus_;
  std::chrono::milliseconds timeout_{500};
  std::uint16_t tag_ = 0;
};

}  // namespace tandem::kinect::detail
