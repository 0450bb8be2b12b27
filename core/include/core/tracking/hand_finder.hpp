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
// A hand held well in front of the torso (a push, a guard, a catch, a clap, the top of a curl) is
// the front of the layer of points that stands out from the chest on that arm's side, wherever the
// fit put the arm: the fitted forearm, foreshortened onto the chest, lies on the chest's surface
// (UTD-MHAD: such hands were fitted 17-20 cm behind the SDK's). Where the fit left the arm hanging
// or its hand behind the chest, a layer closer to the torso counts (a hand held low in front of
// the belly, a clap, a guard); a placed hand that already lies on the found one stays. So is a hand held out in front
// where the arm points at the sensor: seen end-on it is a blob in front of the shoulder, the
// fitted forearm runs down it, and its far end lies low (UTD-MHAD: 13-21 cm below the SDK's).
// With HandTrackOptions::enabled, each hand is reported as a track (hand_track.hpp) that the
// frame's placement (the fitted hand, the forearm's far end, the front of the layer) updates with
// its own noise, gated by how fast a hand moves: where the placements take turns from frame to
// frame, the track does not.
// \context Fixed size, no allocation; one per tracker, one thread.

#include <array>
#include <cstddef>
#include <cstdint>

#include "core/skeleton.hpp"
#include "core/tracking/hand_track.hpp"

namespace tandem::tracking {

class ModelFit;

struct HandFinderOptions {
  bool enabled = true;
  std::size_t minPoints = 6;  // forearm points needed to take its far end
  float maxStepM = 0.25f;     // a hand moves at most this far per frame (7.5 m/s at 30 Hz)
  // The hand held in front of the torso found there (front_hand.cpp), held as a track over the
  // frames with the others (HandTrackOptions::enabled; doc/tuning.md, Tracking: UTD-MHAD's left
  // hand and wrist +2.3 / +2.3 points on subjects 3-4 left out, +5.2 / +4.4 on 1-2).
  bool inFront = true;
  HandTrackOptions track;
  HandPlacementNoise noise;   // each placement's measurement noise for the track
};

class HandFinder {
 public:
  explicit HandFinder(const HandFinderOptions& options = {})
      : options_(options), tracks_{HandTrack(options.track), HandTrack(options.track)} {}
  void reset() noexcept {
    known_.fill(false);
    front_.fill(false);
    frontRun_.fill(0);
    restartTracks();
  }
  // The hands' tracks start again (a new person, no person).
  void restartTracks() noexcept {
    for (HandTrack& t : tracks_) t.reset();
    haveTime_ = false;
  }
  // joint: the fitted pose's joints (camera frame), a copy of them; each arm's hand (and its wrist,
  // a model hand's length back towards the elbow) moved onto the depth where found there.
  // Uses the fit's points as last assigned (ModelFit::assign()). timestampUs: the frame's.
  void place(const ModelFit& fit, std::array<Vec3, kJointCount>& joint,
             std::int64_t timestampUs) noexcept;

 private:
  // Whether the person faces the sensor, by the fitted torso and by the torso's own depth
  // (front_hand.cpp): a hand in front of the torso is looked for only then.
  static bool facesTheSensor(const ModelFit& fit) noexcept;
  // The hand held in front of the torso (front_hand.cpp): true with its palm centre in hand.
  // leftBehind: the fitted hand hangs or lies behind the torso's front, and the layer is looked
  // for closer to the torso.
  bool handInFront(const ModelFit& fit, std::size_t arm, bool leftBehind,
                   Vec3& hand) const noexcept;
  // Each hand (and its wrist, a model hand's length back towards the elbow) reported as its track,
  // updated by the frame's placement.
  void holdAsTracks(const ModelFit& fit, std::array<Vec3, kJointCount>& joint,
                    std::int64_t timestampUs) noexcept;

  enum class Placement : std::uint8_t { Fitted, Found, Front };

  HandFinderOptions options_;
  std::array<Vec3, 2> last_{};  // per arm (left, right), the last frame's reported hand
  std::array<bool, 2> known_{};
  std::array<bool, 2> front_{};      // per arm, its hand found in front of the torso this frame
  std::array<int, 2> frontRun_{};    // per arm, the frames in a row it was found in front, each
  std::array<Vec3, 2> lastFront_{};  // within a step of the last; the last one found
  std::array<Placement, 2> placement_{};  // per arm, where this frame placed its hand
  std::array<HandTrack, 2> tracks_;
  std::int64_t lastUs_ = 0;
  bool haveTime_ = false;
};

}  // namespace tandem::tracking
