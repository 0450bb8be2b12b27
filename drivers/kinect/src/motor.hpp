#pragma once
// The motor, LED and accelerometer of a 1414 on its own USB device (facts §5.1); 1473 and 1517
// have no such device and report NotFound.

#include <chrono>
#include <string>

#include "core/result.hpp"
#include "kinect/protocol.hpp"
#include "usb_internal.hpp"

namespace tandem::kinect::detail {

// The motor device of a 1414 (facts §5.1).
Result<MotorState> readMotor(libusb_device_handle* h, const std::string& bus,
                             std::chrono::milliseconds timeout);
Result<void> writeTilt(libusb_device_handle* h, const std::string& bus, double degrees,
                       std::chrono::milliseconds timeout);
Result<void> writeLed(libusb_device_handle* h, const std::string& bus, Led led,
                      std::chrono::milliseconds timeout);

}  // namespace tandem::kinect::detail
