// Enumeration: what libusb lists, turned into UsbNodes for the pairing rules (pairing.cpp).

#include <array>

#include "kinect/usb.hpp"
#include "usb_internal.hpp"

namespace tandem::kinect {

using detail::busPath;
using detail::usbError;

namespace {

// The serial string, or empty when the device cannot be opened (permission) or has none.
std::string readSerial(libusb_device* dev, const libusb_device_descriptor& d) {
  std::string serial;
  libusb_device_handle* h = nullptr;
  if (d.iSerialNumber == 0 || libusb_open(dev, &h) != 0) return serial;
  std::array<unsigned char, 64> buf{};
  const int len = libusb_get_string_descriptor_ascii(h, d.iSerialNumber, buf.data(),
                                                     static_cast<int>(buf.size()));
  if (len > 0)
    serial.assign(reinterpret_cast<const char*>(buf.data()), static_cast<std::size_t>(len));
  libusb_close(h);
  return serial;
}

}  // namespace

Result<std::vector<DeviceDescription>> UsbContext::enumerate() {
  libusb_device** list = nullptr;
  const ssize_t n = libusb_get_device_list(ctx_, &list);
  if (n < 0)
    return fail(ErrorCode::Io, "cannot list USB devices: " + usbError(static_cast<int>(n)));
  std::vector<UsbNode> nodes;
  for (ssize_t i = 0; i < n; ++i) {
    libusb_device* dev = list[i];
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(dev, &d) != 0 || d.idVendor != kVendorMicrosoft) continue;
    UsbNode node;
    node.vendor = d.idVendor;
    node.product = d.idProduct;
    node.bcdDevice = d.bcdDevice;
    node.bus = busPath(dev);
    node.busNumber = libusb_get_bus_number(dev);
    node.address = libusb_get_device_address(dev);
    if (isCameraNode(node)) node.controller = detail::controllerName(node.busNumber);
    if (isCameraNode(node) || isAudioNode(node)) node.serial = readSerial(dev, d);
    nodes.push_back(std::move(node));
  }
  libusb_free_device_list(list, 1);
  return pairDevices(nodes);
}

}  // namespace tandem::kinect
