#include "demo/tracker_floor.hpp"

#include "demo/demo_run.hpp"

namespace tandem::demo {

Result<JointCosts> measureTrackerFloor(const std::string& routineFile, virt::Exercise exercise,
                                       std::FILE* log) {
  DemoOptions o;
  o.routineFile = routineFile;
  o.exercise = exercise;
  o.person = 0;  // the routine's own performer
  o.level = SourceLevel::Depth;
  o.fast = true;
  o.offscreenOnly = true;
  o.everyNth = 10'000;
  o.size = {320, 180};  // drawn off-screen; the grading does not depend on it
  auto run = runDemoSession(o, log);
  if (!run) return std::unexpected(run.error());
  if (!run->completed)
    return fail(ErrorCode::Refused, "the expert's session through the tracker did not finish");
  return run->rankingCosts;
}

}  // namespace tandem::demo
