#pragma once
// Recording an expert (SPEC §9): the voted skeletons of a take, trimmed by start and stop, with
// steps marked by the next button, made a routine in the expert's own body frame. The kiosk's
// technician mode and `tandem record` feed it the same way.
// \context configure() and finish() off the frame loop (they allocate); start(), push(),
// markStep() and stop() on the loop (no allocation: frames go to storage sized by configure()).

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "core/routine.hpp"
#include "core/skeleton.hpp"

namespace tandem::record {

struct RoutineInfo {
  std::string id;  // "" : made from the name (lower case, digits, '-')
  std::uint32_t version = 1;
  std::string name;
  std::string description;
  std::string author;
  std::string recorded;               // YYYY-MM-DD; "" : today (UTC)
  std::vector<std::string> captions;  // of the steps, in order; missing ones read "Step k"
};

class RoutineRecorder {
 public:
  Result<void> configure(std::size_t maxFrames);
  void start(std::int64_t timestampUs) noexcept;
  // A voted skeleton (the main sensor's frame); kept only between start and stop.
  void push(const Skeleton& voted) noexcept;
  // The next button during the take: a new step begins at this time.
  void markStep(std::int64_t timestampUs) noexcept;
  void stop(std::int64_t timestampUs) noexcept;
  bool recording() const noexcept { return started_ && !stopped_; }
  std::size_t frames() const noexcept { return count_; }
  bool overflowed() const noexcept { return overflowed_; }

  // The routine: every frame turned into the body frame of the take's first second, steps from
  // the marks, validated as a routine file is (validateRoutine).
  Result<Routine> finish(const RoutineInfo& info) const;

 private:
  std::vector<Skeleton> frames_;
  std::vector<std::int64_t> marks_;
  std::size_t count_ = 0, markCount_ = 0;
  std::int64_t startUs_ = 0, stopUs_ = 0;
  bool started_ = false, stopped_ = false, overflowed_ = false;
};

// "Bar curl, slow" -> "bar-curl-slow".
std::string routineIdFromName(std::string_view name);

}  // namespace tandem::record
