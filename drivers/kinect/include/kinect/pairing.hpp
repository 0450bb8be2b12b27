#pragma once
// Which USB devices make one Kinect (facts §1.1), as pure rules on what enumeration saw: the model
// from product id and bcdDevice, the motor of a 1414 and the audio device of a 1473/1517 paired to
// their camera by topology. No USB here, so the rules are unit-tested on plain values.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace tandem::kinect {

enum class Model : std::uint8_t { Kinect1414, Kinect1473, Kinect1517 };
const char* modelName(Model m) noexcept;

struct DeviceDescription {
  Model model = Model::Kinect1414;
  std::string serial;      // camera serial string (all zeros on 1473/1517, facts §1.1)
  std::string bus;         // "BUS-PORT.PORT...", stable across replug on the same port
  std::string controller;  // host controller the camera hangs off (PCI name when sysfs tells)
  std::uint8_t busNumber = 0;
  std::uint8_t address = 0;
  bool hasMotor = false;  // a 02b0 sibling was paired (1414 only)
  std::string motorBus;
};

// One device as enumeration saw it.
struct UsbNode {
  std::uint16_t vendor = 0;
  std::uint16_t product = 0;
  std::uint16_t bcdDevice = 0;
  std::string bus;  // port path, as DeviceDescription::bus
  std::uint8_t busNumber = 0;
  std::uint8_t address = 0;
  std::string serial;      // empty when it could not be read
  std::string controller;  // cameras only
};

bool isCameraNode(const UsbNode& n) noexcept;
bool isMotorNode(const UsbNode& n) noexcept;
bool isAudioNode(const UsbNode& n) noexcept;
// PID 0x02BF is the 1517; on 0x02AE, bcdDevice 0x010B is the 1414 and anything else a 1473.
Model modelOf(std::uint16_t product, std::uint16_t bcdDevice) noexcept;
// "1-2.3" -> "1-2": the hub a device hangs off.
std::string parentPath(const std::string& bus);
// A serial that names no device: empty or all zeros (the 1473/1517 camera, facts §1.1).
bool serialIsBlank(const std::string& serial) noexcept;

// The cameras among nodes with their siblings paired, sorted by bus path. Rule by rule over all
// cameras, so that a far camera cannot take a near camera's sibling: same parent hub, then the
// only one left on the bus, then the only one left on the system (facts §1.1). A motor pairs only
// with a 1414; an audio device gives its serial to a camera whose own serial is blank.
std::vector<DeviceDescription> pairDevices(std::span<const UsbNode> nodes);

}  // namespace tandem::kinect
