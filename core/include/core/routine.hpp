#pragma once
// An expert routine (SPEC §9): the expert's fused skeletons in the expert's own body frame at
// 30 Hz, with what a person and a technician need to know about it. A plain value; the codec in
// routine_file.hpp turns it into bytes and back, validating everything.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/coaching/cue.hpp"
#include "core/limb_scores.hpp"
#include "core/result.hpp"
#include "core/skeleton.hpp"

namespace tandem {

// Format 2 adds further takes of the expert and the author's cues, format 3 the tracker's floor,
// format 4 that floor at each of the expert's frames; a routine is written in the oldest format
// that holds it (one take, no cues, no floor: format 1,
// byte for byte as before, so its content hash, which keys the stored sessions, stays), and every
// format is read.
inline constexpr std::uint32_t kRoutineFormatVersion = 4;
inline constexpr std::uint32_t kOldestRoutineFormatVersion = 1;
inline constexpr std::int64_t kRoutineFramePeriodUs = 33'333;  // 30 Hz (SPEC §1)

// A named part of the routine (e.g. "step forward with the left foot", or a pause), frames
// [firstFrame, lastFrame] inclusive. Steps are in order and do not overlap.
struct RoutineStep {
  std::uint32_t firstFrame = 0;
  std::uint32_t lastFrame = 0;
  std::string caption;

  bool operator==(const RoutineStep&) const = default;
};

// The author's own words for an error of one limb (SPEC §7.2, §9): said instead of the box's
// for that limb and kind of error (Low..Moving), e.g. "Tuck your elbows in" for the left upper
// arm too far forward.
struct RoutineCue {
  std::size_t limb = 0;
  coaching::CueKind kind = coaching::CueKind::None;
  std::string text;

  bool operator==(const RoutineCue&) const = default;
};

struct Routine {
  std::uint32_t formatVersion = kRoutineFormatVersion;  // of the file it came from
  std::uint32_t version = 1;  // of this routine: a newer recording of the same id has a higher one
  std::string id;             // stable: lower-case letters, digits and '-', e.g. "bar-curl"
  std::string name;           // shown on the screen, e.g. "Bar curl"
  std::string description;    // may hold line breaks
  std::string author;
  std::string recorded;  // recording date, YYYY-MM-DD
  std::vector<RoutineStep> steps;
  Sensitivity nu = defaultSensitivity();  // per joint (SPEC §7, paper eq. 6)
  std::vector<RoutineCue> cues;           // none or more, one per limb and kind
  // Voted skeletons in the expert's body frame, timestamps strictly increasing (about 30 Hz).
  std::vector<Skeleton> frames;
  // Further takes of the routine by the expert, each in its own body frame and under the same
  // rules as frames: one recording is a noisy template, so a session is graded against every
  // take, its cost the mean over them (gradeAgainstTakes). Steps and repetitions refer to the first take, frames.
  std::vector<std::vector<Skeleton>> moreTakes;
  // What the box's own body tracker adds to the expert (SPEC §7.2, the score's yardstick,
  // core/coaching/session_score.hpp): per joint, the session cost's term of the expert's own
  // performance seen through the box's depth sensors and tracker, graded against this routine.
  // Absent where it was not measured: a routine recorded through the box holds it already in the
  // spread of its takes.
  std::optional<JointCosts> trackerFloor;
  // The same expert's live cost through the tracker (the grading's, as the coach reads it: with
  // its forgetting, dead zone and range tolerance) at each frame of the first take, where the
  // warping path matched it: what the tracker adds to a limb's live cost at that moment of the
  // routine (the coach's floor, core/coaching/coach.hpp). One per frame, or empty where not
  // measured; only with trackerFloor.
  std::vector<JointCosts> trackerLiveFloor;

  // The step that frame k lies in, or nullptr between steps.
  const RoutineStep* stepAt(std::size_t frame) const noexcept;
  double durationSeconds() const noexcept;
  std::size_t takes() const noexcept { return 1 + moreTakes.size(); }
  // Take k (0: frames).
  const std::vector<Skeleton>& take(std::size_t k) const noexcept {
    return k == 0 ? frames : moreTakes[k - 1];
  }
};

// Adds a further take of the expert to the routine (a recorded routine's frames: its own body
// frame, about 30 Hz) and raises the routine's version, as its content changed. The result is
// checked as a routine file is (validateRoutine); on failure the routine is left as it was.
Result<void> addTake(Routine& routine, std::vector<Skeleton> take);

}  // namespace tandem
