#include "motor.hpp"

#include <array>

namespace tandem::kinect::detail {

Result<MotorState> readMotor(libusb_device_handle* h, const std::string& bus,
                             std::chrono::milliseconds timeout) {
  std::array<std::byte, kMotorStateBytes> buf{};
  const int rc = libusb_control_transfer(
      h, kRequestTypeIn, kMotorGetState, 0, 0, reinterpret_cast<unsigned char*>(buf.data()),
      static_cast<std::uint16_t>(buf.size()), timeoutMs(timeout));
  if (rc < 0) return std::unexpected(usbFailure(rc, bus));
  const auto s = parseMotorState(std::span(buf).first(static_cast<std::size_t>(rc)));
  if (!s) return fail(ErrorCode::Io, "short accelerometer reply from the motor at " + bus);
  return *s;
}

Result<void> writeTilt(libusb_device_handle* h, const std::string& bus, double degrees,
                       std::chrono::milliseconds timeout) {
  const int rc =
      libusb_control_transfer(h, kRequestTypeOut, kMotorSetTilt, tiltRequestValue(degrees), 0,
                              nullptr, 0, timeoutMs(timeout));
  if (rc < 0) return std::unexpected(usbFailure(rc, bus));
  return {};
}

Result<void> writeLed(libusb_device_handle* h, const std::string& bus, Led led,
                      std::chrono::milliseconds timeout) {
  const int rc =
      libusb_control_transfer(h, kRequestTypeOut, kMotorSetLed, static_cast<std::uint16_t>(led), 0,
                              nullptr, 0, timeoutMs(timeout));
  if (rc < 0) return std::unexpected(usbFailure(rc, bus));
  return {};
}

}  // namespace tandem::kinect::detail
