#pragma once
// Calibration (SPEC §5): the rigid transform of every sensor into the main sensor's frame, the
// user's limb lengths and body frame, from about two seconds of the user standing in view.
//
// For sensor k the pairs are the joints that both the main sensor and sensor k report Tracked in
// the same (paired) frame. The transform is the least-squares rigid fit by SVD (Kabsch/Umeyama
// without scale, reflection corrected), made robust by a deterministic RANSAC over minimal
// samples followed by a refit on the inliers, so that a wrong joint cannot spoil it. It is refused,
// with the reason, when it cannot be trusted: too few pairs, points (nearly) collinear, residual too
// large, a sensor not seeing the user.
// \context Runs off the frame loop (it allocates); the result is a plain value.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/body_frame.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace tandem {

inline constexpr std::size_t kMaxSensors = 8;

struct RigidFitOptions {
  std::size_t minPairs = 12;
  float inlierThresholdM = 0.06f;   // a pair farther than this from the fit is an outlier
  float maxResidualRmsM = 0.04f;    // refuse a fit whose inlier RMS exceeds this
  float minInlierFraction = 0.6f;
  float minSpreadM = 0.10f;         // second principal extent of the points: not collinear
  int ransacIterations = 300;
  std::uint32_t seed = 0x7a4d3u;
};

struct RigidFit {
  RigidTransform transform;  // maps `from` points onto `to` points
  float residualRmsM = 0;    // over the inliers
  std::size_t pairs = 0;
  std::size_t inliers = 0;
};

// Least-squares rigid transform from `from` to `to` (equal sizes >= 3), no outlier handling.
RigidTransform kabsch(std::span<const Vec3> from, std::span<const Vec3> to);

// The robust fit above.
Result<RigidFit> fitRigidTransform(std::span<const Vec3> from, std::span<const Vec3> to,
                                   const RigidFitOptions& options = {});

// Length of the limb from each joint's parent to the joint; [0] is 0.
using LimbLengths = std::array<float, kJointCount>;

struct Calibration {
  std::size_t sensorCount = 0;
  std::array<RigidTransform, kMaxSensors> sensorToMain{};  // [0] is the identity
  std::array<float, kMaxSensors> residualMm{};
  std::array<std::size_t, kMaxSensors> pairs{};
  LimbLengths limbLengths{};
  BodyFrame bodyFrame;
};

struct CalibrationOptions {
  RigidFitOptions fit;
  std::size_t minFramesPerSensor = 15;  // frames in which a sensor tracks the user
  float minLimbLengthM = 0.02f;
  float maxLimbLengthM = 0.80f;
};

// Collects paired frames over the calibration window and solves.
class Calibrator {
 public:
  Calibrator(std::size_t sensorCount, std::size_t maxFrames);

  // One skeleton per sensor, each in its own sensor's frame, taken at (about) the same time.
  void add(std::span<const Skeleton> perSensor);
  std::size_t frames() const { return frames_.size() / sensorCount_; }
  // Forgets the collected frames and keeps the room for them (a new calibration window).
  void clear() noexcept { frames_.clear(); }

  // `up` is the main sensor's up direction (minus gravity) when an accelerometer gives it.
  Result<Calibration> solve(const CalibrationOptions& options = {},
                            std::optional<Vec3> up = std::nullopt) const;

 private:
  std::size_t sensorCount_;
  std::size_t maxFrames_;
  std::vector<Skeleton> frames_;  // [frame][sensor]
};

}  // namespace tandem
