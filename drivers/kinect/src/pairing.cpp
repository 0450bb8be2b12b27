#include "kinect/pairing.hpp"

#include <algorithm>
#include <array>

#include "kinect/protocol.hpp"

namespace tandem::kinect {

namespace {
// Audio device PIDs: 1414/1473, and the three of the K4W (facts §1.1).
constexpr std::array<std::uint16_t, 4> kPidsAudio = {0x02AD, 0x02BE, 0x02C3, 0x02BB};
}  // namespace

const char* modelName(Model m) noexcept {
  switch (m) {
    case Model::Kinect1414:
      return "Kinect v1 (1414)";
    case Model::Kinect1473:
      return "Kinect v1 (1473)";
    case Model::Kinect1517:
      return "Kinect for Windows (1517)";
  }
  return "Kinect v1";
}

bool isCameraNode(const UsbNode& n) noexcept {
  return n.vendor == kVendorMicrosoft && (n.product == kPidCamera || n.product == kPidCameraK4w);
}

bool isMotorNode(const UsbNode& n) noexcept {
  return n.vendor == kVendorMicrosoft && n.product == kPidMotor;
}

bool isAudioNode(const UsbNode& n) noexcept {
  return n.vendor == kVendorMicrosoft &&
         std::find(kPidsAudio.begin(), kPidsAudio.end(), n.product) != kPidsAudio.end();
}

Model modelOf(std::uint16_t product, std::uint16_t bcdDevice) noexcept {
  if (product == kPidCameraK4w) return Model::Kinect1517;
  return bcdDevice == kBcdCamera1414 ? Model::Kinect1414 : Model::Kinect1473;
}

std::string parentPath(const std::string& bus) {
  const auto dot = bus.find_last_of(".-");
  return dot == std::string::npos ? bus : bus.substr(0, dot);
}

bool serialIsBlank(const std::string& serial) noexcept {
  return serial.find_first_not_of('0') == std::string::npos;
}

std::vector<DeviceDescription> pairDevices(std::span<const UsbNode> nodes) {
  struct Sibling {
    const UsbNode* node;
    bool used = false;
  };
  std::vector<Sibling> motors;
  std::vector<Sibling> audios;
  std::vector<DeviceDescription> cameras;
  for (const auto& n : nodes) {
    if (isMotorNode(n)) {
      motors.push_back({&n});
    } else if (isAudioNode(n)) {
      audios.push_back({&n});
    } else if (isCameraNode(n)) {
      DeviceDescription c;
      c.model = modelOf(n.product, n.bcdDevice);
      c.serial = n.serial;
      c.bus = n.bus;
      c.controller = n.controller;
      c.busNumber = n.busNumber;
      c.address = n.address;
      cameras.push_back(std::move(c));
    }
  }
  auto pairAll = [&](std::vector<Sibling>& pool, auto&& wants, auto&& assign) {
    std::vector<bool> done(cameras.size(), false);
    for (int rule = 0; rule < 3; ++rule) {
      for (std::size_t i = 0; i < cameras.size(); ++i) {
        const auto& c = cameras[i];
        if (done[i] || !wants(c)) continue;
        auto match = [&](const UsbNode& x) {
          if (rule == 0)
            return x.busNumber == c.busNumber && parentPath(x.bus) == parentPath(c.bus);
          if (rule == 1) return x.busNumber == c.busNumber;
          return true;
        };
        Sibling* hit = nullptr;
        int hits = 0;
        for (auto& m : pool) {
          if (!m.used && match(*m.node)) {
            hit = &m;
            ++hits;
          }
        }
        if (hits != 1) continue;
        hit->used = true;
        done[i] = true;
        assign(cameras[i], *hit->node);
      }
    }
  };
  pairAll(
      motors, [](const DeviceDescription& c) { return c.model == Model::Kinect1414; },
      [](DeviceDescription& c, const UsbNode& m) {
        c.hasMotor = true;
        c.motorBus = m.bus;
      });
  pairAll(
      audios, [](const DeviceDescription& c) { return serialIsBlank(c.serial); },
      [](DeviceDescription& c, const UsbNode& a) {
        if (!a.serial.empty()) c.serial = a.serial;
      });
  std::sort(cameras.begin(), cameras.end(),
            [](const auto& a, const auto& b) { return a.bus < b.bus; });
  return cameras;
}

}  // namespace tandem::kinect
