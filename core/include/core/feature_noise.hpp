#pragma once
// What sensor noise does to each grading feature (SPEC §7.1: equal effort costs the same on every
// limb). A unit direction's noise grows as sigma / length: the 8 cm hand or the 10 cm lower spine
// turns by several degrees from jitter alone, the 40 cm thigh by a fraction of one. The product
// measures, per feature, the RMS deviation of the direction from its mean over a still window
// (the calibration window at the kiosk, the stillest second of a recording), Tracked frames only,
// and grades each joint only beyond a dead zone of kDeadZoneSigmas times the combined noise of
// the user and the expert:
//   tau_i = kDeadZoneSigmas * sqrt(sigma_user_i^2 + sigma_expert_i^2).
// The direction difference of two noisy unit vectors is (near enough) a 2-D Gaussian whose RMS is
// that combined sigma; its norm exceeds twice its RMS with probability exp(-4) = 1.8 %
// (Rayleigh), so two sigmas keep noise alone out of the cost while an error of a few degrees
// beyond it counts in full.

#include <span>

#include "core/idtw.hpp"

namespace tandem {

inline constexpr float kDeadZoneSigmas = 2.0f;

struct FeatureNoise {
  JointCosts sigma{};   // RMS direction deviation per joint's feature (radians, small angles)
  JointCosts length{};  // median length of each feature's limb (metres; 0: unknown)
};

// Without a measurement: the Kinect v1 SDK's jitter (about 4 mm per axis and joint) over the
// typical limb lengths of a 1.75 m adult, sigma = 2 * 4 mm / length (two ends, two axes across
// the limb).
FeatureNoise typicalFeatureNoise() noexcept;

// Measured over skeletons (in the body frame) of a person standing still. A feature with fewer
// than 10 Tracked frames keeps the typical value; every value is kept within [0.25, 4] times the
// typical one, and the limb lengths are the median over Tracked frames (a window that was not
// still, or a perfectly noiseless source, must not switch the dead zone off or make it swallow real
// errors). No allocation (the frame loop calls it at the start of a session); the lengths are the
// median of the first kNoiseLengthSamples Tracked frames.
inline constexpr std::size_t kNoiseLengthSamples = 128;
FeatureNoise measureFeatureNoise(std::span<const Skeleton> still) noexcept;

JointCosts deadZone(const FeatureNoise& user, const FeatureNoise& expert,
                    float sigmas = kDeadZoneSigmas) noexcept;

}  // namespace tandem
