// The hand placed on the depth (hand_finder.hpp).

#include "core/tracking/hand_finder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>

#include "body_tracker_parts.hpp"
#include "core/tracking/model_fit.hpp"

namespace tandem::tracking {

using namespace detail;

namespace {

// A hand hangs when it lies no higher than this above HipCenter and no farther than this in front
// of the torso's front surface: beside the thigh (the hanging SDK hand is 5-15 cm under HipCenter).
constexpr float kHangingAboveHipM = 0.05f;
constexpr float kHangingInFrontM = 0.10f;

// The fitted hand within this of the found one agrees with the depth (the virtual Kinect's fitted
// hands lie 2-3 cm from the truth); the found one is blended in over the next kBlendM.
constexpr float kAgreeM = 0.03f;
constexpr float kBlendM = 0.03f;

// Two arms' hands found in front within this of each other are one hand (a hand's length and a
// half), which lies on the middle within kMiddleM.
constexpr float kSameHandM = 0.12f;
constexpr float kMiddleM = 0.04f;
// An arm's placed hand within this of a hand found on the middle may be one of two hands together.
constexpr float kTogetherM = 0.25f;
// A hand placed this far in front of the torso's front surface is held out in front already.
constexpr float kHeldOutM = 0.10f;
// cos 45 degrees: an arm from its shoulder to the hand found in front within this of the view ray
// towards the sensor points at it, foreshortened in the image to under 71 % of its length.
constexpr float kEndOnCos = 0.707f;
// A hand found in front farther than a frame's step from the one reported before: found so for
// this many frames in a row (each within a step of the last) and nearer the sensor than the
// reported hand by this much, it is the hand. UTD-MHAD subjects 1-2 chose 2 frames over 3 and 5
// (the forearm's far end or the fitted hand left 15 cm behind the SDK's on the chest, the front
// hand refused by the step for good: 89 % of those hands over 10 cm off); the margin keeps the
// virtual horse mane's sweeping hands as they were (0 and 5 cm lost it 0.7 and 0.3 points
// within 10 cm; 10 and 15 cm none), the real figures alike from 0 to 15 cm (doc/tuning.md).
constexpr int kFrontWinsFrames = 2;
constexpr float kFrontWinsNearerM = 0.10f;
// A hand found in front farther than this many frames' steps from the fitted hand, where no hand
// was reported on the depth the frame before (the fitted one hung beside the thigh), is taken
// once found kFrontWinsFrames in a row as well, where the hands are held as tracks: no hand comes
// so far in one frame, the other hand come across the middle can, and the track taking it holds
// it (the virtual brush knee's turned person: the left arm took the right hand 67 cm from its own
// for a frame, and the track followed it; doc/tuning.md). Frame by frame such a frame stays one,
// and the wait would cost every frame where the layer comes and goes.
constexpr float kFarFromFittedSteps = 2.0f;
// The hand placed within this of the hand found in front is that hand already (the virtual
// Kinect's fitted hands lie 2-3 cm from the truth, the front of the layer on the hand's surface
// 3-4 cm from its centre): it stays; farther off, the one found is blended in over kFrontBlendM.
// Chosen on the virtual Kinect with the close layer (front_hand.cpp; 3 cm and blend 3 cm
// cost the horse stance's chambered fists 0.5 cm, 8 cm and 4 cm the bar curl's 0.2 mm), the real
// figures within 0.2 point from 0 to 10 cm (doc/tuning.md).
constexpr float kFrontAgreeM = 0.10f;
constexpr float kFrontBlendM = 0.03f;

struct Arm {
  J shoulder, elbow, wrist, hand;
  Part forearm;
};
constexpr std::array<Arm, 2> kArms = {{
    {J::ShoulderLeft, J::ElbowLeft, J::WristLeft, J::HandLeft, Part::ForearmL},
    {J::ShoulderRight, J::ElbowRight, J::WristRight, J::HandRight, Part::ForearmR},
}};

}  // namespace

void HandFinder::place(const ModelFit& fit, std::array<Vec3, kJointCount>& joint,
                       std::int64_t timestampUs) noexcept {
  if (!options_.enabled) return;
  placement_.fill(Placement::Fitted);
  const BodyPose& pose = fit.pose();
  const BodyModel& model = fit.model();
  const std::span<const Vec3> points = fit.points();
  const std::span<const std::int8_t> parts = fit.parts();
  const Vec3 hc = pose.joint[idx(J::HipCenter)];
  // How far a point stands out in front of the torso's drawn front surface (under the torso's base
  // its lean's start holds).
  const TorsoFront torso(hc, pose.up, pose.fwd, model);
  auto inFrontOfTorso = [&](const Vec3& p) {
    return torso.standOut(p, std::max(torso.along(p), 0.0f));
  };
  // The hands in front of the torso (front_hand.cpp), each within a frame's step of the last.
  std::array<Vec3, 2> inFront{};
  const bool facing = options_.inFront && facesTheSensor(fit);
  // Each fitted hand hanging beside the thigh (left to the fit below).
  std::array<bool, 2> hanging{};
  for (std::size_t a = 0; a < kArms.size(); ++a) {
    const Vec3 h = pose.joint[idx(kArms[a].hand)];
    const float hFront = inFrontOfTorso(h);
    hanging[a] = (h - hc).dot(pose.up) < kHangingAboveHipM && hFront < kHangingInFrontM;
    const bool leftBehind = hanging[a] || hFront < 0.0f;
    front_[a] = facing && handInFront(fit, a, leftBehind, inFront[a]);
    const bool steady =
        front_[a] && frontRun_[a] > 0 && (inFront[a] - lastFront_[a]).norm() <= options_.maxStepM;
    frontRun_[a] = front_[a] ? (steady ? frontRun_[a] + 1 : 1) : 0;
    lastFront_[a] = inFront[a];
    // Farther than a frame's step from the hand reported before, it is taken once it has been
    // found steadily for kFrontWinsFrames nearer the sensor than that hand by kFrontWinsNearerM:
    // the hand came forward and the forearm's far end or the fitted hand stayed on the chest.
    const bool wins = frontRun_[a] >= kFrontWinsFrames &&
                      inFront[a].norm() <= last_[a].norm() - kFrontWinsNearerM;
    const float fromFitted = (inFront[a] - h).norm();
    if (options_.track.enabled && front_[a] && !known_[a] &&
        fromFitted > kFarFromFittedSteps * options_.maxStepM && frontRun_[a] < kFrontWinsFrames)
      front_[a] = false;
    if (front_[a] && known_[a] && (inFront[a] - last_[a]).norm() > options_.maxStepM && !wins)
      front_[a] = false;
  }
  for (std::size_t a = 0; a < kArms.size(); ++a) {
    const Arm& arm = kArms[a];
    const Vec3 e = pose.joint[idx(arm.elbow)];
    const Vec3 h = pose.joint[idx(arm.hand)];
    // Hanging beside the thigh: left to the fit.
    if (hanging[a]) {
      known_[a] = false;
      continue;
    }
    const Vec3 axis = h - e;
    const float length = axis.norm();
    if (!(length > 1e-3f)) continue;
    const Vec3 u = axis / length;
    // The far end of the forearm's points along its axis (the fingertips' surface).
    const auto forearm = static_cast<std::int8_t>(arm.forearm);
    float far = -1e9f;
    std::size_t n = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (parts[i] != forearm) continue;
      far = std::max(far, (points[i] - e).dot(u));
      ++n;
    }
    if (n < options_.minPoints) continue;
    // The palm's centre a hand's length back from the far end; across the axis, the centre of
    // the points of that last hand's length (the blob's own centre line, not the model's), on the
    // surface the sensor sees: the SDK's hand lies there, not on the forearm's axis behind it
    // (doc/tuning.md: pushed back to the axis, the hands of UTD-MHAD subjects 1-2 lay a further
    // 0.4-1.1 cm behind the SDK's, and fewer of them within 10 cm).
    const float palm = far - model.hand;
    Vec3 across = Vec3::Zero();
    std::size_t m = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (parts[i] != forearm) continue;
      const Vec3 d = points[i] - e;
      const float t = d.dot(u);
      if (t < palm - model.hand) continue;
      across += d - u * t;
      ++m;
    }
    if (m == 0 || !(palm > 0.0f)) continue;
    across /= static_cast<float>(m);
    Vec3 found = e + u * palm + across;
    if (!found.allFinite()) continue;
    if (known_[a] && (found - last_[a]).norm() > options_.maxStepM) {
      known_[a] = false;  // a jump: the fitted hand this frame, the next one judged afresh
      continue;
    }
    last_[a] = found;
    known_[a] = true;
    // Where the fitted hand already agrees with the depth's within the fit's own noise it stays;
    // farther off, the found hand is taken, blended in over kBlendM so that it does not jump.
    const float off = (found - h).norm();
    const float w = std::clamp((off - kAgreeM) / kBlendM, 0.0f, 1.0f);
    const Vec3 placed = h + w * (found - h);
    const Vec3 dir = (placed - e).normalized();
    joint[idx(arm.hand)] = placed;
    joint[idx(arm.wrist)] = placed - dir * model.hand;
    placement_[a] = Placement::Found;
  }
  // A hand found in front of the torso is reported there where the fit and the forearm's far end
  // left it on or behind the chest (the fitted forearm of an arm brought up in front of the chest,
  // foreshortened onto it, lies on the chest's surface); a hand they already hold out in front
  // stays as they placed it (the virtual Kinect's arms, followed by the fit: doc/tuning.md), but
  // for an arm pointing at the sensor, seen end-on, whose placed hand lies off the blob's front.
  // One hand found by both arms (each arm's layer reaches a little across the middle): the arm on
  // whose side it lies has it; on the middle, the arm whose hand lies nearer, and the other one
  // too where its hand is near (hands together in a clap), not a hand hanging far below.
  if (front_[0] && front_[1] && (inFront[0] - inFront[1]).norm() < kSameHandM) {
    const Vec3 found = 0.5f * (inFront[0] + inFront[1]);
    const float side = (found - hc).dot(pose.left);
    const float d0 = (joint[idx(kArms[0].hand)] - found).norm();
    const float d1 = (joint[idx(kArms[1].hand)] - found).norm();
    if (side > kMiddleM || (side >= -kMiddleM && d0 <= d1 && d1 > kTogetherM)) front_[1] = false;
    if (side < -kMiddleM || (side <= kMiddleM && d1 < d0 && d0 > kTogetherM)) front_[0] = false;
  }
  // A hand found where the other arm already holds its hand, far from this arm's own, is the other
  // hand come across the middle (a hand brushing past the other side).
  const std::array<Vec3, 2> held = {joint[idx(kArms[0].hand)], joint[idx(kArms[1].hand)]};
  for (std::size_t a = 0; a < kArms.size(); ++a)
    if (front_[a] && (inFront[a] - held[1 - a]).norm() < kSameHandM &&
        (inFront[a] - held[a]).norm() > kTogetherM)
      front_[a] = false;
  for (std::size_t a = 0; a < kArms.size(); ++a) {
    if (!front_[a]) continue;
    const Arm& arm = kArms[a];
    const float front = inFrontOfTorso(joint[idx(arm.hand)]);
    // Held out already, it stays, unless the arm points at the sensor: seen end-on, its points
    // are a blob in front of the shoulder and the fitted forearm, free to turn about the view ray,
    // runs down it (UTD-MHAD: hands held forward at shoulder height placed 13-21 cm low by the
    // forearm's far end); the hand is the blob's front where the placed hand lies farther from the
    // sensor, below it and more than a hand's length off (an arm the fit follows holds its hand
    // there already; without "below", the virtual horse mane's right hand lay 6.4 -> 7.3 cm off:
    // doc/tuning.md).
    const Vec3 s = pose.joint[idx(arm.shoulder)];
    const Vec3 placed = joint[idx(arm.hand)];
    const bool endOn = (inFront[a] - s).normalized().dot(-s.normalized()) > kEndOnCos &&
                       inFront[a].norm() < placed.norm() &&
                       (inFront[a] - placed).norm() > model.hand &&
                       (inFront[a] - placed).dot(pose.up) > 0.0f;
    if (front > kHeldOutM && !endOn) {
      front_[a] = false;
      continue;
    }
    // Where the placed hand already lies on the hand found, it stays; farther off, the found one
    // is blended in so that it does not jump.
    const float w =
        std::clamp(((inFront[a] - placed).norm() - kFrontAgreeM) / kFrontBlendM, 0.0f, 1.0f);
    if (!(w > 0.0f)) {
      front_[a] = false;
      continue;
    }
    const Vec3 taken = placed + w * (inFront[a] - placed);
    const Vec3 dir = (taken - pose.joint[idx(arm.elbow)]).normalized();
    joint[idx(arm.hand)] = taken;
    joint[idx(arm.wrist)] = taken - dir * model.hand;
    last_[a] = taken;
    known_[a] = true;
    placement_[a] = Placement::Front;
  }
  if (options_.track.enabled) holdAsTracks(fit, joint, timestampUs);
}

void HandFinder::holdAsTracks(const ModelFit& fit, std::array<Vec3, kJointCount>& joint,
                              std::int64_t timestampUs) noexcept {
  const BodyPose& pose = fit.pose();
  // The time since the last frame from the frames' clock; a clock that stands or jumps (a replay
  // without one, a gap) counts as the sensor's 30 Hz.
  constexpr float kFrameS = 1.0f / 30.0f;
  float dt = kFrameS;
  if (haveTime_ && timestampUs > lastUs_) dt = static_cast<float>(timestampUs - lastUs_) * 1e-6f;
  if (!(dt <= 0.2f)) dt = kFrameS;
  lastUs_ = timestampUs;
  haveTime_ = true;
  for (std::size_t a = 0; a < kArms.size(); ++a) {
    const Arm& arm = kArms[a];
    HandTrack& track = tracks_[a];
    const Vec3 placed = joint[idx(arm.hand)];
    const Vec3 fitted = pose.joint[idx(arm.hand)];
    const HandPlacementNoise& noise = options_.noise;
    const float deviation = placement_[a] == Placement::Front   ? noise.frontM
                            : placement_[a] == Placement::Found ? noise.foundM
                                                                : noise.fittedM;
    track.predict(dt);
    // A placement on the depth (the forearm's far end, the front of the layer) is the hand's
    // surface: gated by the hand's speed alone. The fitted hand, where it is the frame's placement
    // or stands in for a depth placement not taken, by the track's uncertainty too: the fitted
    // forearm left on the chest while the hand is held out does not pull the track back.
    // Taken, the fitted hand leaves a depth placement refused before it pending (update(), not
    // take()): where the fit and the depth take turns placing the hand apart (the virtual horse
    // stance's person turned 40 degrees: the fitted hand 45 cm off, the forearm's far end 16-19
    // cm, every other frame), the depth's own placements restart the track after restartFrames.
    if (placement_[a] == Placement::Fitted) {
      if (!track.update(placed, deviation)) track.take(placed, deviation);
    } else if (!track.take(placed, deviation, HandTrack::Gate::Speed)) {
      track.update(fitted, noise.fittedM);
    }
    track.endFrame();
    // Nothing taken for restartFrames: the track goes towards the frame's placement by its gain.
    if (track.lost()) {
      track.update(placed, deviation, HandTrack::Gate::None);
      track.endFrame();
    }
    const Vec3 hand = track.position();
    const Vec3 toHand = hand - pose.joint[idx(arm.elbow)];
    const float length = toHand.norm();
    if (!(length > 1e-3f) || !hand.allFinite()) continue;
    joint[idx(arm.hand)] = hand;
    joint[idx(arm.wrist)] = hand - toHand * (fit.model().hand / length);
  }
}

}  // namespace tandem::tracking
