#pragma once
// What the box's body tracker adds to a routine's expert (Routine::trackerFloor, SPEC §7.2; the
// score's yardstick, core/coaching/session_score.hpp): the routine's own performer, the canonical
// virtual person (seed 0) that the shipped routines are recorded from, doing the exercise
// correctly before the demo's two virtual Kinects at depth level, through the kiosk's whole path
// (body tracking, calibration, voting, grading) against the routine file; per joint the closed
// session cost's terms. Deterministic to the runs' own spread (the loop's worker threads).
// \context the calling thread becomes the frame loop's thread for the run.

#include <cstdio>
#include <string>

#include "core/idtw.hpp"
#include "core/result.hpp"
#include "virtual_kinect/motion.hpp"

namespace tandem::demo {

Result<JointCosts> measureTrackerFloor(const std::string& routineFile, virt::Exercise exercise,
                                       std::FILE* log);

}  // namespace tandem::demo
