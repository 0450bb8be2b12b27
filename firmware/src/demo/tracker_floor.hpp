#pragma once
// What the box's body tracker adds to a routine's expert (Routine::trackerFloor and
// trackerLiveFloor, SPEC §7.2; the score's yardstick, core/coaching/session_score.hpp; the
// coach's floor, core/coaching/coach.hpp): the routine's own performer, the canonical virtual
// person (seed 0) that the shipped routines are recorded from, doing the exercise correctly
// before the demo's two virtual Kinects at depth level, through the kiosk's whole path (body
// tracking, calibration, voting, grading) against the routine file. Deterministic to the runs'
// own spread (the loop's worker threads).
// \context the calling thread becomes the frame loop's thread for the run.

#include <cstdio>
#include <span>
#include <string>
#include <vector>

#include "core/grading.hpp"
#include "core/idtw.hpp"
#include "core/result.hpp"
#include "virtual_kinect/motion.hpp"

namespace tandem::demo {

// The live floor at a frame is the expert's highest live cost through the tracker over
// kLiveFloorDraws runs (each start pressed 0.5 s later: another draw of the sensors' noise) and
// over kLiveFloorLagFrames frames on either side (the open end's match lags or leads a person by
// about that, grading.hpp kLiveLookaheadFrames).
inline constexpr std::size_t kLiveFloorDraws = 3;
inline constexpr std::size_t kLiveFloorLagFrames = kLiveLookaheadFrames;

struct TrackerFloor {
  JointCosts session{};  // per joint the closed session cost's terms (Routine::trackerFloor)
  // Per frame of the routine's first take, the live cost per joint there (trackerLiveFloor).
  std::vector<JointCosts> live;
};

Result<TrackerFloor> measureTrackerFloor(const std::string& routineFile, virt::Exercise exercise,
                                         std::FILE* log);

// The live floor from a session's live costs by expert frame (NaN where not matched): a frame
// the warping path skipped takes the larger of its nearest matched neighbours'. Empty when no
// frame was matched.
std::vector<JointCosts> liveFloorOf(std::span<const JointCosts> byExpertFrame);

}  // namespace tandem::demo
