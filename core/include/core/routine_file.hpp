#pragma once
// The routine file (SPEC §9): versioned, self-describing, a readable text header that a
// technician can read with `head`, then the frames in binary, and a SHA-256 over both.
//
//   tandem-routine 1                          magic and format version (first line)
//   id: bar-curl
//   version: 3                                routine version (integer; for downgrade checks)
//   name: Bar curl
//   description: Curl the bar ...\nKeep ...   '\n' and '\\' escaped; no other control characters
//   author: Tandem
//   recorded: 2026-12-15
//   nu: 10 10 10 ... (20 numbers, SPEC §2 joint order)
//   step: 0 59 Lift the bar                   first and last frame (inclusive), caption
//   cue: left-upper-arm forward Tuck it in    format 2: the author's words for a limb's error
//   frames: 240
//   more-takes: 228 251                       format 2 on: the frames of each further take
//   tracker-floor: 0.1 0 0.34 ... (20)        format 3 on: Routine::trackerFloor, per joint
//   tracker-live-floor: 240                   format 4 only: Routine::trackerLiveFloor's frames
//   frame-layout: i64le-time-us 20x(f32le-x f32le-y f32le-z u8-state)
//   sha256: <64 hex digits>                   over the header lines above it and the frame data
//   end
//   <frames x 268 bytes>                      the first take, then each further take's
//   <live-floor frames x 80 bytes>            format 4: 20x f32le per frame of the first take;
//                                             nothing after them
//
// Format 2 differs only by its `cue` lines (the limb's name with '-' for spaces, a kind of
// error: low, high, forward, back, wide, narrow, bent, straight, moving; then the words); a
// routine without cues is written as format 1. Format 3 adds the `tracker-floor` line (20 numbers
// in SPEC §2 joint order, each finite, from 0 to kMaxTrackerFloor); a routine without a floor is
// written as format 1 or 2 as before. Format 4 adds the `tracker-live-floor` line, the first
// take's frame count, and after the takes' frames that many rows of 20 f32le (SPEC §2 joint
// order, each finite, from 0 to kMaxTrackerFloor), covered by the checksum; a routine without
// a live floor is written as before. Every format is read.
// The lines come in exactly this order, each once, except `step` (none or more, in frame order)
// and `cue` (none or more, after the steps, one per limb and kind);
// anything else is refused. contentHash() is the SHA-256 of the canonical encoding (what
// encodeRoutine writes), so it equals the sha256 line of every file the tools write, and equal
// content gives an equal hash whoever wrote it.
// A routine of one take is written as format 1, one of several as format 2, one with a tracker's
// floor as format 3, one with its live floor per frame as format 4; all are read.
// Decoding checks, before anything is used: the magic and a known format version, every key, the
// limits below, the checksum, every number finite, coordinates within kMaxRoutineCoordinateM,
// tracking states known, timestamps strictly increasing with no gap over kMaxRoutineGapUs,
// plausible limb lengths (each limb's median over the frames in [kMinLimbMedianM,
// kMaxLimbMedianM], no single frame's limb over kMaxLimbFrameM), steps inside the frames, in order
// and not overlapping; every take alike. Errors are BadInput, "line N: ..." in the header,
// "frame K: ..." in the first take's frames, "take T frame K: ..." in a further take's.
//
// Limits, and how they were chosen: the longest routine is 10 minutes (the paper's exercises take
// under a minute; SPEC §11 benchmarks 3 minutes), which bounds the loop's memory; strings are
// what fits on the screen (name, caption) or a page (description); lengths bound a human body
// with the Kinect's joint noise (a forearm is ~0.25 m, a thigh ~0.45 m).

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/base/sha256.hpp"
#include "core/result.hpp"
#include "core/routine.hpp"

namespace tandem {

inline constexpr std::size_t kMinRoutineFrames = 30;  // one second: a body frame and a DTW need it
inline constexpr std::size_t kMaxRoutineFrames = 10 * 60 * 30;
inline constexpr std::size_t kMaxRoutineTakes = 5;  // an expert's takes of one routine
inline constexpr std::size_t kMaxRoutineSteps = 64;
inline constexpr std::size_t kMaxRoutineIdLength = 64;
inline constexpr std::size_t kMaxRoutineNameLength = 80;
inline constexpr std::size_t kMaxRoutineAuthorLength = 80;
inline constexpr std::size_t kMaxRoutineDescriptionLength = 2000;
inline constexpr std::size_t kMaxRoutineCaptionLength = 120;
inline constexpr std::size_t kMaxRoutineCues = 64;
inline constexpr std::size_t kMaxRoutineCueLength = 90;  // a sentence the screen shows whole
inline constexpr std::size_t kMaxRoutineHeaderBytes = 64 * 1024;
inline constexpr std::size_t kRoutineFrameBytes = 8 + kJointCount * 13;
inline constexpr std::size_t kRoutineLiveFloorBytes = kJointCount * 4;
inline constexpr std::size_t kMaxRoutineFileBytes =
    kMaxRoutineHeaderBytes + kMaxRoutineTakes * kMaxRoutineFrames * kRoutineFrameBytes +
    kMaxRoutineFrames * kRoutineLiveFloorBytes;
inline constexpr float kMaxRoutineCoordinateM = 5.0f;  // from the expert's hip centre
inline constexpr std::int64_t kMaxRoutineGapUs = 1'000'000;
inline constexpr float kMinLimbMedianM = 0.02f;
inline constexpr float kMaxLimbMedianM = 0.80f;
inline constexpr float kMaxLimbFrameM = 1.20f;
inline constexpr float kMaxSensitivity = 1000.0f;
inline constexpr float kMaxTrackerFloor = 10.0f;  // a joint's cost: chords of at most 2, weighted

// sha256: the checksum's hash (core computes none; the box passes io::sha256Hex).

// The file's bytes. The routine must be valid (validateRoutine); encodeRoutine does not check.
std::vector<std::byte> encodeRoutine(const Routine& routine, Sha256Hex sha256);

// Every check above; the routine on success.
Result<Routine> decodeRoutine(std::span<const std::byte> bytes, Sha256Hex sha256);

// The checks of decodeRoutine on a value (for a routine made by a tool before it is written).
Result<void> validateRoutine(const Routine& routine);

// SHA-256 (64 lower-case hex digits) of the routine's content: exactly what the file's sha256
// line holds, so equal content gives an equal hash whoever wrote the file. The session database
// keys routines by it.
std::string contentHash(const Routine& routine, Sha256Hex sha256);

}  // namespace tandem
