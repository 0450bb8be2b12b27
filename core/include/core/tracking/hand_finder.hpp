#pragma once
// The hand placed on the depth (SPEC §4): the fit draws the hand a fixed length past the wrist,
// along the forearm's principal direction, so a forearm fitted a little short, long or off its
// points puts the hand wherever the model's lengths say. A hand held away from the body (raised,
// in front of it, out to the side) is the far end of the arm's own depth blob: the forearm's
// points, taken along the forearm's axis from the elbow, end at the fingertips; the palm's centre
// (the SDK's hand joint) lies a hand's length (wrist to palm centre) back from that end, on the
// blob's own centre line. A hanging hand is left to the fit: beside the thigh its points merge
// with the leg's and the far end would run down the leg.
// The previous frame's hand is the prior: a hand found farther from it than a hand moves in one
// frame is a jump onto some other surface, and the fitted hand is kept. So is a fitted hand within
// a few centimetres of the found one (it agrees with the depth; the found one is blended in
// beyond), and an arm cut by the view's edge (its points end there: BodyTracker leaves it).
// \context Fixed size, no allocation; one per tracker, one thread.

#include <array>
#include <cstddef>

#include "core/skeleton.hpp"

namespace tandem::tracking {

class ModelFit;

struct HandFinderOptions {
  bool enabled = true;
  std::size_t minPoints = 6;  // forearm points needed to take its far end
  float maxStepM = 0.25f;     // a hand moves at most this far per frame (7.5 m/s at 30 Hz)
};

class HandFinder {
 public:
  explicit HandFinder(const HandFinderOptions& options = {}) : options_(options) {}
  void reset() noexcept { known_.fill(false); }
  // joint: the fitted pose's joints (camera frame), a copy of them; each arm's hand (and its wrist,
  // a model hand's length back towards the elbow) moved onto the depth where found there.
  // Uses the fit's points as last assigned (ModelFit::assign()).
  void place(const ModelFit& fit, std::array<Vec3, kJointCount>& joint) noexcept;

 private:
  HandFinderOptions options_;
  std::array<Vec3, 2> last_{};  // per arm (left, right), the last frame's reported hand
  std::array<bool, 2> known_{};
};

}  // namespace tandem::tracking
