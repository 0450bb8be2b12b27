#pragma once
// The Kinect v1's raw 11-bit disparity and its relation to millimetres, as the virtual sensor uses
// it: the driver's one model (kinect/protocol.hpp, protocol facts §4.1, §4.2), so that the virtual
// sensor quantises depth exactly where the real one does, its depth error growing with the square
// of the distance like the real sensor's, and its table is the driver's table.

#include <algorithm>
#include <array>
#include <cstdint>

#include "kinect/protocol.hpp"

namespace tandem::virt {

inline constexpr std::uint16_t kRawNoReading = kinect::kRawNoValue;  // protocol facts §3.5
inline constexpr int kRawTableSize = static_cast<int>(kinect::kRawRange);

// The device's zero-plane parameters (protocol facts §4.1, typical values by default).
using DisparityParams = kinect::ZeroPlaneParams;

// raw -> mm by the driver's model; 0 at or beyond the pole.
inline double mmFromRaw(double raw, const DisparityParams& p = {}) {
  return kinect::disparityToMm(raw, p);
}
// The inverse of mmFromRaw: the (fractional) raw disparity the sensor would measure at depth mm.
inline double rawFromMm(double mm, const DisparityParams& p = {}) {
  return kinect::mmToDisparity(mm, p);
}

// The driver's 2048-entry raw -> mm table: entry 2047, pole entries and entries beyond
// kinect::kMaxMillimetres are 0 (no reading).
inline std::array<std::uint16_t, kRawTableSize> rawToMmTable(const DisparityParams& p = {}) {
  std::array<std::uint16_t, kRawTableSize> t{};
  const auto table = kinect::DepthTable::fromZeroPlane(p);
  std::copy(table.table().begin(), table.table().end(), t.begin());
  return t;
}

}  // namespace tandem::virt
