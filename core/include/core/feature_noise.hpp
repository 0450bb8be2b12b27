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

// Measured over skeletons (in the body frame) of a person standing still, per feature over its
// Tracked frames. Only the still frames count. The window is the start pose (a countdown, or the
// earliest stillest second of a recording, which begins in its start pose: SPEC §9), and where it
// holds the pose for less than its length the routine's first movement enters it at its end
// (an expert who stands for 0.4 s and then lifts a knee). So the frames at the window's end that
// lie further from the window's median direction than noise could take them are left out:
// further than kMotionSigmas times the larger of the robust RMS (from the median deviation, as a
// Rayleigh distribution relates the two) and the typical sigma. Noise alone goes that far with
// probability exp(-9) = 1e-4 per frame. The typical floor: a departure that the sensor's typical
// noise could make is no clear movement (a very steady sensor's robust RMS lies below the typical
// one, and a trunk settling by 2 degrees as an arm rises stays counted, as before). Frames before
// the end always count: an isolated mistracked frame, or a recording's glitchy first frames, are
// the sensor's noise. Where the movement fills more than half the window (a recording that moves
// from its first frame, as a clip of one repetition does) the trimming cannot find it, but the
// movement's smoothness gives it away: sensor noise changes from one frame to the next by about
// sqrt(2) times its RMS, a limb that turns over the window spreads far more than it changes per
// frame. So where the spread exceeds kMovementSpreadRatio times the frame-to-frame jitter (the
// RMS of successive differences over sqrt(2)) the window is not still, and the feature keeps at
// most the typical value: a dead zone measured on a moving limb swallows that limb's errors. Tremor
// and real jitter change from frame to frame and are kept. A feature with fewer than
// kMinNoiseSamples Tracked
// frames keeps the typical value; every value is kept within [0.25, 4] times the typical one,
// and the limb lengths are the median over Tracked frames (a window that was not still, or a
// perfectly noiseless source, must not switch the dead zone off or make it swallow real errors).
// No allocation (the frame loop calls it at the start of a session); only the first
// kNoiseLengthSamples Tracked frames of each feature count.
inline constexpr std::size_t kNoiseLengthSamples = 128;
inline constexpr std::size_t kMinNoiseSamples = 10;
inline constexpr float kMotionSigmas = 3.0f;
inline constexpr float kMovementSpreadRatio = 2.0f;
FeatureNoise measureFeatureNoise(std::span<const Skeleton> still) noexcept;

JointCosts deadZone(const FeatureNoise& user, const FeatureNoise& expert,
                    float sigmas = kDeadZoneSigmas) noexcept;

}  // namespace tandem
