#pragma once
// The Kinects `tandem sensors` opens: each one's description, sensor (or why it did not open),
// its latest depth frame; streaming them all for a while and the report of each one's counters.

#include <memory>
#include <string>
#include <vector>

#include "kinect/usb.hpp"

namespace tandem::cli {

struct AttachedKinect {
  kinect::DeviceDescription desc;
  std::unique_ptr<kinect::KinectSensor> sensor;
  std::string error;
  DepthImage frame;
  bool haveFrame = false;
  bool saved = false;
};

// Streams every opened device for `seconds`, or (seconds <= 0) until each has a frame, at most
// 5 s; returns the seconds streamed. ok turns false where a device does not start.
double streamDevices(std::vector<AttachedKinect>& devices, double seconds, bool& ok);

// Per device: frames, drops, packet errors, reconnects, frame rate, accelerometer and state; as
// JSON, or (after streaming) as text.
void printDeviceReport(const std::vector<AttachedKinect>& devices, double streamedSeconds, bool streamed,
                       bool json);

}  // namespace tandem::cli
