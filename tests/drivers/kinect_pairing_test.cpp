// Which devices make one Kinect (facts §1.1), on plain values: no USB.

#include <gtest/gtest.h>

#include "kinect/pairing.hpp"
#include "kinect/protocol.hpp"

namespace tandem::kinect {
namespace {

UsbNode node(std::uint16_t pid, std::string bus, std::string serial = {},
             std::uint16_t bcd = kBcdCamera1414) {
  UsbNode n;
  n.vendor = kVendorMicrosoft;
  n.product = pid;
  n.bcdDevice = bcd;
  n.busNumber = static_cast<std::uint8_t>(std::stoi(bus.substr(0, bus.find('-'))));
  n.bus = std::move(bus);
  n.serial = std::move(serial);
  return n;
}

TEST(KinectPairing, ModelsFromProductAndBcd) {
  EXPECT_EQ(modelOf(kPidCamera, 0x010B), Model::Kinect1414);
  EXPECT_EQ(modelOf(kPidCamera, 0x0200), Model::Kinect1473);
  EXPECT_EQ(modelOf(kPidCameraK4w, 0x010B), Model::Kinect1517);
}

TEST(KinectPairing, ParentPathAndBlankSerials) {
  EXPECT_EQ(parentPath("1-2.3"), "1-2");
  EXPECT_EQ(parentPath("1-2"), "1");
  EXPECT_TRUE(serialIsBlank(""));
  EXPECT_TRUE(serialIsBlank("0000000000000000"));
  EXPECT_FALSE(serialIsBlank("A00366A08793039A"));
}

TEST(KinectPairing, EachMotorGoesToTheCameraOnItsHub) {
  // Listed in an order that a first-come rule would get wrong.
  const std::vector<UsbNode> nodes = {node(kPidMotor, "1-2.2"), node(kPidCamera, "1-1.1", "A"),
                                      node(kPidMotor, "1-1.2"), node(kPidCamera, "1-2.1", "B")};
  const auto cams = pairDevices(nodes);
  ASSERT_EQ(cams.size(), 2u);
  EXPECT_EQ(cams[0].bus, "1-1.1");
  EXPECT_EQ(cams[0].motorBus, "1-1.2");
  EXPECT_EQ(cams[1].bus, "1-2.1");
  EXPECT_EQ(cams[1].motorBus, "1-2.2");
}

TEST(KinectPairing, FallsBackToTheOnlyMotorOnTheBusThenOnTheSystem) {
  auto onBus = pairDevices(std::vector{node(kPidCamera, "1-1.1", "A"), node(kPidMotor, "1-4")});
  ASSERT_EQ(onBus.size(), 1u);
  EXPECT_TRUE(onBus[0].hasMotor);
  EXPECT_EQ(onBus[0].motorBus, "1-4");
  auto anywhere =
      pairDevices(std::vector{node(kPidCamera, "1-1.1", "A"), node(kPidMotor, "3-2.2")});
  EXPECT_EQ(anywhere[0].motorBus, "3-2.2");
  // Two candidates and no rule to choose: no motor rather than the wrong one.
  auto ambiguous = pairDevices(std::vector{node(kPidCamera, "1-1.1", "A"), node(kPidMotor, "2-1.2"),
                                           node(kPidMotor, "3-1.2")});
  EXPECT_FALSE(ambiguous[0].hasMotor);
}

TEST(KinectPairing, OnlyA1414TakesAMotorAndABlankSerialComesFromAudio) {
  const std::vector<UsbNode> nodes = {node(kPidCamera, "1-1.1", "0000000000000000", 0x0200),
                                      node(kPidMotor, "1-1.2"), node(0x02AD, "1-1.3", "AUDIO")};
  const auto cams = pairDevices(nodes);
  ASSERT_EQ(cams.size(), 1u);
  EXPECT_EQ(cams[0].model, Model::Kinect1473);
  EXPECT_FALSE(cams[0].hasMotor);
  EXPECT_EQ(cams[0].serial, "AUDIO");
  // A camera with its own serial keeps it.
  const auto own =
      pairDevices(std::vector{node(kPidCamera, "1-1.1", "CAM"), node(0x02AD, "1-1.3", "AUDIO")});
  EXPECT_EQ(own[0].serial, "CAM");
}

TEST(KinectPairing, OtherDevicesAreIgnored) {
  UsbNode mouse = node(0x0040, "1-3");
  UsbNode other = node(kPidCamera, "1-4");
  other.vendor = 0x1234;
  EXPECT_TRUE(pairDevices(std::vector{mouse, other}).empty());
}

}  // namespace
}  // namespace tandem::kinect
