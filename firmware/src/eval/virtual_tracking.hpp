#pragma once
// Body tracking against the virtual Kinect's truth (SPEC §13, the paper's experiment III-A in
// simulation): three virtual people of different sizes and builds, facing the front sensor within
// 45 degrees, do each exercise; the tracker turns every depth frame into a skeleton, compared with
// the ground truth per joint. With two sensors the second stands 45 degrees further round; the
// two tracked skeletons are calibrated against each other over the first two seconds
// (core/calibration.hpp) and voted into one (core/voting.hpp), and the fused skeleton is compared
// with the front sensor's truth, against the front sensor alone.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/joints.hpp"
#include "core/result.hpp"
#include "virtual_kinect/motion.hpp"

namespace tandem::eval {

inline constexpr std::size_t kVirtualTrackingPeople = 3;

struct JointStats {
  std::size_t visible = 0, visibleWithin10 = 0, visibleNotTracked = 0;
  double visibleError = 0;
  std::size_t hidden = 0, hiddenTracked = 0;
  std::size_t tracked = 0, trackedWithin10 = 0;
  // Over the frames after calibration, every joint: the front sensor alone and the fused one.
  std::size_t compared = 0;
  double singleError = 0, fusedError = 0;
  // The second sensor's joints hidden from it, and those of them it reports Tracked (these are
  // what outvote the front sensor in the fused skeleton).
  std::size_t sideHidden = 0, sideHiddenTracked = 0;
  void add(const JointStats& o);
};

struct ExerciseStats {
  std::string name;
  std::array<JointStats, kJointCount> joints{};
  std::size_t frames = 0;
  double trackSeconds = 0;  // the front sensor's tracking time
  std::size_t calibrationsRefused = 0;
  std::string calibrationNote;
  JointStats all() const;
};

// How the depth reaches the tracker: the Kinect v1's 640x480 with the room in view, or as other
// recordings come (another resolution, the background already removed).
struct DepthInput {
  int width = 640, height = 480;  // the intrinsics scale with the image (320x240: exactly half)
  bool personOnly = false;        // every pixel that does not show the person reads 0
};

struct VirtualTrackingOptions {
  std::vector<virt::Exercise> exercises;
  bool twoSensors = false;  // front and left45
  std::size_t people = kVirtualTrackingPeople;
  double seconds = -1;  // per performance; <= 0: one cycle, at most 20 s
  DepthInput input;
};

struct VirtualTrackingReport {
  std::vector<ExerciseStats> exercises;
  std::array<JointStats, kJointCount> joints{};  // over every exercise
  JointStats all;
  std::size_t frames = 0;
  double trackSeconds = 0;
};

Result<VirtualTrackingReport> evaluateVirtualTracking(const VirtualTrackingOptions& options);

}  // namespace tandem::eval
