#include "core/routine.hpp"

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

}  // namespace tandem
