#include "core/routine.hpp"

#include <string>

#include "core/routine_file.hpp"

namespace tandem {

const RoutineStep* Routine::stepAt(std::size_t frame) const noexcept {
  for (const RoutineStep& s : steps) {
    if (frame >= s.firstFrame && frame <= s.lastFrame) return &s;
  }
  return nullptr;
}

double Routine::durationSeconds() const noexcept {
  if (frames.size() < 2) return 0;
  return static_cast<double>(frames.back().timestampUs - frames.front().timestampUs) * 1e-6 +
         static_cast<double>(kRoutineFramePeriodUs) * 1e-6;
}

Result<void> addTake(Routine& routine, std::vector<Skeleton> take) {
  if (routine.takes() >= kMaxRoutineTakes) {
    return fail(ErrorCode::InvalidArgument, "routine '" + routine.id + "' already holds " +
                                                std::to_string(routine.takes()) +
                                                " takes, the most a routine may");
  }
  routine.moreTakes.push_back(std::move(take));
  ++routine.version;
  if (auto c = validateRoutine(routine); !c) {
    routine.moreTakes.pop_back();
    --routine.version;
    return fail(c.error().code, "the new take: " + c.error().message);
  }
  return {};
}

}  // namespace tandem
