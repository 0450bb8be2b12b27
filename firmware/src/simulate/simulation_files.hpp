#pragma once
// The virtual Kinect to files (SPEC §3.2), as `tandem simulate` writes them. For each sensor:
//   OUT/SENSOR/depth/NNNNNN.png   16-bit grey, millimetres (0 = no reading)
//   OUT/SENSOR/color/NNNNNN.png   false colour (near red .. far blue, black = no reading); with
//                                 overlay the true skeleton drawn on it (green visible, red not)
//   OUT/SENSOR/truth.csv          true joints in that sensor's frame with visibility
//   OUT/SENSOR/skeleton.csv       the SDK-like skeleton, the project's skeleton CSV
//   OUT/SENSOR/raw/NNNNNN.png     with raw: the 11-bit disparity values (2047 = no reading)
// and OUT/truth.csv, the true joints in the room frame; for an exercise OUT/truth.json, the true
// repetitions (whole cycles of the exercise) and joint angles (virtual_kinect/repetition_truth.hpp):
//   {"exercise", "mistake", "cycle_seconds", "repetitions", "repetition_frames": [[first, last]],
//    "rom": {angle: [range per repetition]}, "angles": {angle: [degrees per frame]}}

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "virtual_kinect/virtual_kinect.hpp"

namespace tandem::simulate {

struct SimulationRequest {
  std::shared_ptr<const virt::MotionSource> motion;
  std::shared_ptr<const virt::Performance> performance;  // an exercise's, for truth.json
  std::string exercise;                                  // its name, for truth.json
  bool mistake = false;
  std::vector<virt::Placement> placements;
  std::uint64_t seed = 1;    // sensor k's noise seed is seed * 131 + k + 1
  std::int64_t skewUs = 0;   // sensor k's timestamps offset by k times this
  std::uint64_t frames = 0;  // at 30 Hz
  bool images = true, overlay = false, raw = false;
  std::filesystem::path out;
};

Result<void> writeSimulation(const SimulationRequest& request);

// NNNNNN.png: frame k's image file.
std::string frameName(std::uint64_t k);

}  // namespace tandem::simulate
