#pragma once
// One scripted kiosk session on virtual sensors, from idle to result: what `tandem demo` runs, and
// what the end-to-end tests run (with a simulated clock, a small frame and a sensor that
// vanishes for a while).
// \context the calling thread becomes the frame loop's thread for the run.

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "display/geometry.hpp"
#include "loop/frame_loop.hpp"
#include "speech/speaker.hpp"
#include "virtual_kinect/camera.hpp"
#include "virtual_kinect/motion.hpp"

namespace tandem::demo {

struct DemoOptions {
  std::string outDir;  // "" : no PNGs
  virt::Exercise exercise = virt::Exercise::BarCurl;
  bool mistake = false;
  std::uint64_t person = 3;
  double sessionSeconds = 0;  // 0: the routine's end plus the grace
  int everyNth = 10;
  display::Size size{1280, 720};
  bool offscreenOnly = false;
  bool fast = false;  // simulated clock
  bool feedback = true;
  double startPressS = 1.0;  // when the script presses start (from the loop's start)
  // Make this sensor vanish from `vanishFromS` to `vanishUntilS` seconds into the session.
  std::optional<std::size_t> vanishSensor;
  double vanishFromS = 2.0, vanishUntilS = 4.0;
  double resultHoldS = 2.0;  // the result stays this long before the run ends
  double limitS = 180.0;     // the whole run gives up after this (loop time)
  std::string routinesDir;   // looked at first for the exercise's routine ("" : the shipped ones)
  std::string routineFile;   // this routine file instead of the exercise's ("" : the exercise's)
  // The session is stored in <stateDir>/sessions.db under this profile (added when absent), as
  // the kiosk stores it ("" : not stored; an empty profile: the guest).
  std::string stateDir;
  std::string profile;
  // The virtual sensors' depth image (their skeletons need it only for visibility): tests use a
  // quarter of the pixels to run quickly.
  Intrinsics sensorIntrinsics = virt::kinectV1Intrinsics();
  // Skeleton level: the virtual Kinect's SDK-like skeletons. Depth level: its depth images go
  // through body tracking, as a real Kinect's do.
  SourceLevel level = SourceLevel::Skeleton;
  // The session's spoken track as a WAV file ("" : none): each cue where the box would say it
  // on the session's timeline, silence between.
  std::string audioOut;
};

// The Kinect v1's camera at half the resolution (same field of view).
Intrinsics halfResolution(const Intrinsics& in);

struct DemoOutcome {
  bool completed = false;  // reached the result
  bool offscreen = true;
  std::string screen;  // the attached screen's description, when used
  std::uint64_t pngs = 0;
  loop::SessionOutcome session;
  JointCosts rankingCosts{};  // the session cost's terms per joint (the score's, CueStage)
  // The live cost per joint at each frame of the routine's first take (CueStage::
  // liveCostsByExpertFrame(): NaN where the warping path did not match it).
  std::vector<JointCosts> liveCostsByExpertFrame;
  loop::LoopCounters counters;
  loop::LoopTimings timings;
  double wallSeconds = 0;
  double fps = 0;
  // The screens seen (state changes) and notices seen during the session, for tests.
  std::vector<kiosk::State> states;
  bool sawLostNotice = false, sawBackNotice = false;
  std::uint64_t framesWhileVanished = 0;  // fused frames while the sensor was away
  std::uint64_t fusedAfterReturn = 0;
  std::uint64_t returnedSensorFramesAfter = 0;
  std::string worstLimbs[3];
  std::string routineSource;  // the routine file used, or how it was made
  bool stored = false;        // the session committed to <stateDir>/sessions.db
  std::int64_t profileId = 0;
  std::string summaryJson;
  // With audioOut: what became of each cue said during the session (times on the loop's clock),
  // the session's start and end on that clock, and the track's length.
  std::vector<speech::CueRecord> spokenCues;
  std::int64_t sessionStartUs = 0, sessionEndUs = 0;
  double trackSeconds = 0;
};

Result<DemoOutcome> runDemoSession(const DemoOptions& options, std::FILE* log);

}  // namespace tandem::demo
