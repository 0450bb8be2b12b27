#include "virtual_kinect/repetition_truth.hpp"

#include <cmath>

namespace tandem::virt {

Skeleton trueBodySkeleton(const std::array<Vec3, kJointCount>& room, const Vec3& origin) {
  // The room frame has +x the person's left and +z the way they face; the body frame has +x
  // their right and faces -z: a half turn about y.
  Skeleton s;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const Vec3 d = room[j] - origin;
    s.position[j] = Vec3(-d.x(), d.y(), -d.z());
    s.state[j] = TrackingState::Tracked;
  }
  return s;
}

RepetitionTruth repetitionTruth(const Performance& p, std::span<const std::int64_t> times) {
  RepetitionTruth t;
  t.cycleSeconds = p.clipCycleSeconds();
  if (times.empty()) return t;
  const Vec3 origin = p.jointsAt(double(times[0]) * 1e-6)[index(Joint::HipCenter)];
  t.angles.reserve(times.size());
  AngleExtent extent;
  std::size_t first = 0;
  double nextEnd = t.cycleSeconds;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double wall = double(times[k]) * 1e-6;
    t.angles.push_back(motionAngles(trueBodySkeleton(p.jointsAt(wall), origin)));
    extent.add(t.angles.back());
    if (p.performanceSeconds(wall) >= nextEnd) {  // this frame closes a cycle
      t.repetitions.push_back({first, k, extent.ranges()});
      extent.reset();
      extent.add(t.angles.back());
      first = k + 1;
      nextEnd += t.cycleSeconds;
    }
  }
  return t;
}

}  // namespace tandem::virt
