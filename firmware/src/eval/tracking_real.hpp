#pragma once
// Body tracking on real depth against the Kinect SDK's own skeleton (SPEC §13 "On real people"):
// UTD-MHAD's sequences (Chen, Jafari, Kehtarnavaz, ICIP 2015; data/README.md): 320x240 depth
// with the background removed and the SDK's 20 joints per frame. The SDK's skeleton space has x
// to the image's right and the dataset names the person's left and right the other way round
// from ours: its x is negated and its left and right joints exchanged before comparing.
//
// Figures per joint: the share within 10 cm of the SDK's joint and the median error; the signed
// mean offset and its spread in the person's body frame (from the SDK's skeleton: across from
// the hips and shoulders, up along the spine, forward towards the sensor): a joint placed by
// another definition than the SDK's shows as an offset, a tracking failure as spread. Per action
// and per subject the share of all joints within 10 cm. Jitter: the people start their action
// at once (no sequence's first second is still: the SDK's hands move 10-40 cm in it), so each
// joint's frame-to-frame noise over the first second is measured instead of its spread: its
// deviation from the midpoint of the frames before and after (ours and the SDK's).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace tandem::eval {

struct RealSequence {
  std::string name;  // aA_sS_tT
  std::string dir;
  int action = 0, subject = 0, trial = 0;
};

// The sequences of a UTD-MHAD folder (aA_sS_tT/depth/NNNNNN.png + reference.txt), by action,
// subject, trial; only those of the given subjects and actions (each: all when empty).
Result<std::vector<RealSequence>> listUtdMhad(const std::string& dir,
                                              const std::vector<int>& subjects,
                                              const std::vector<int>& actions = {});

// The SDK's skeleton rows of one sequence in our skeleton space (x negated, left and right
// exchanged), every joint Tracked; refuses a malformed row with the file's name and line.
Result<std::vector<Skeleton>> readUtdMhadReference(const std::string& path);

struct JointFigures {
  std::size_t frames = 0, within10 = 0;
  float medianErrorM = 0;
  Vec3 meanOffsetM = Vec3::Zero();    // body frame: left, up, forward (towards the sensor)
  Vec3 offsetSpreadM = Vec3::Zero();  // standard deviation per axis
  double ratio() const {
    return frames ? static_cast<double>(within10) / static_cast<double>(frames) : 0.0;
  }
};

struct ShareFigures {
  std::string name;
  std::size_t joints = 0, within10 = 0;
  double ratio() const {
    return joints ? static_cast<double>(within10) / static_cast<double>(joints) : 0.0;
  }
};

struct JitterFigures {
  std::size_t sequences = 0;
  // The frame-to-frame noise over each first second, RMS pooled (m): ours and the SDK's.
  double torsoM = 0, handsM = 0, sdkTorsoM = 0, sdkHandsM = 0;
  std::array<double, kJointCount> jointM{}, sdkJointM{};
};

struct RealTrackingReport {
  std::size_t sequences = 0, frames = 0;
  double msPerFrame = 0;
  JointFigures all;
  ShareFigures sameIndex;                     // all joints, depth frame k against the SDK's row k
  std::array<std::size_t, 3> lagSequences{};  // sequences whose SDK stream lags 0, 1, 2 frames
  std::array<JointFigures, kJointCount> joints{};
  std::vector<ShareFigures> actions, subjects;
  JitterFigures jitter;
};

// Tracks every sequence from its first frame with a fresh tracker and compares depth frame k with
// the SDK's row k - lag: the SDK's stream lags the depth by 0-2 frames (data/README.md), the lag
// that brings them closest is taken per sequence (sameIndex keeps the figure without it).
Result<RealTrackingReport> evaluateRealTracking(const std::vector<RealSequence>& sequences);

// The joints the jitter target calls torso and hands.
bool isTorsoJoint(std::size_t joint);
bool isHandJoint(std::size_t joint);

}  // namespace tandem::eval
