#pragma once
// What the files of the libusb transport share: error mapping, port paths, and the open
// camera/motor handle that several owners may hold.

#include <libusb.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "core/base/clock.hpp"
#include "core/result.hpp"

namespace tandem::kinect::detail {


unsigned timeoutMs(std::chrono::milliseconds t) noexcept;
std::string usbError(int rc);
// "BUS-PORT.PORT...": the device's place, stable across a replug on the same port.
std::string busPath(libusb_device* dev);
// The host controller of a bus: the PCI (or platform) device above /sys/bus/usb/devices/usbN.
std::string controllerName(std::uint8_t busNumber);
// A libusb error on the device at bus, with the ErrorCode and advice for the person at the box.
Error usbFailure(int rc, const std::string& bus);

// An open libusb device handle, closed (and the kernel driver re-attached) when the last owner
// lets go. The sensor holds it while open; a transfer pool holds it while any of its transfers may
// be in flight, so a handle is never closed under a transfer the kernel still owns.
// \context close happens on whichever thread drops the last reference, never inside a callback.
class DeviceHandle {
 public:
  DeviceHandle(libusb_device_handle* h, bool claimed) noexcept : h_(h), claimed_(claimed) {}
  ~DeviceHandle();
  DeviceHandle(const DeviceHandle&) = delete;
  DeviceHandle& operator=(const DeviceHandle&) = delete;

  libusb_device_handle* get() const noexcept { return h_; }
  void reattachKernelDriverOnClose() noexcept { reattach_ = true; }

 private:
  libusb_device_handle* h_;
  bool claimed_;
  bool reattach_ = false;
};

}  // namespace tandem::kinect::detail
