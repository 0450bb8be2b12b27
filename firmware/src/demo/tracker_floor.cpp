#include "demo/tracker_floor.hpp"

#include <algorithm>
#include <cmath>

#include "demo/demo_run.hpp"

namespace tandem::demo {

std::vector<JointCosts> liveFloorOf(std::span<const JointCosts> byFrame) {
  const std::size_t n = byFrame.size();
  const auto matched = [&](std::size_t k) { return !std::isnan(byFrame[k][1]); };
  std::vector<JointCosts> out(n);
  std::size_t before = n;  // the last matched frame so far
  bool any = false;
  for (std::size_t k = 0; k < n; ++k) {
    if (matched(k)) {
      out[k] = byFrame[k];
      before = k;
      any = true;
      continue;
    }
    std::size_t after = k + 1;
    while (after < n && !matched(after)) ++after;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const float a = before < n ? byFrame[before][j] : 0.0f;
      const float b = after < n ? byFrame[after][j] : 0.0f;
      out[k][j] = std::max(a, b);
    }
  }
  if (!any) out.clear();
  return out;
}

Result<TrackerFloor> measureTrackerFloor(const std::string& routineFile, virt::Exercise exercise,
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
  TrackerFloor floor;
  for (std::size_t draw = 0; draw < kLiveFloorDraws; ++draw) {
    // Start pressed later: the same performance on another draw of the sensors' noise (their
    // noise is keyed to the frame number, doc/tuning.md "Reproducible runs at depth").
    o.startPressS = 1.0 + 0.5 * static_cast<double>(draw);
    auto run = runDemoSession(o, log);
    if (!run) return std::unexpected(run.error());
    if (!run->completed)
      return fail(ErrorCode::Refused, "the expert's session through the tracker did not finish");
    if (draw == 0) floor.session = run->rankingCosts;  // the score's floor: the first draw
    std::vector<JointCosts> live = liveFloorOf(run->liveCostsByExpertFrame);
    if (live.empty())
      return fail(ErrorCode::Refused, "the expert's session through the tracker matched no frame");
    if (floor.live.empty()) floor.live.assign(live.size(), JointCosts{});
    // Per frame, the highest over the draws and over the open end's lag on either side.
    const std::size_t n = live.size();
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t from = k > kLiveFloorLagFrames ? k - kLiveFloorLagFrames : 0;
      const std::size_t to = std::min(n - 1, k + kLiveFloorLagFrames);
      for (std::size_t i = from; i <= to; ++i)
        for (std::size_t j = 0; j < kJointCount; ++j)
          floor.live[k][j] = std::max(floor.live[k][j], live[i][j]);
    }
  }
  return floor;
}

}  // namespace tandem::demo
