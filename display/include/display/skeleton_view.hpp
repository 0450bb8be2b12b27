#pragma once
// The skeleton seen in 3-D (SPEC §7.2, §10): a perspective camera in the body frame, from a
// three-quarter angle by default, so that a forward swing, a lean or a knee that does not come up
// toward the sensor shows on the screen. The camera never follows the person: it looks at a stage
// of fixed size about the body frame's origin (the calibration pose's HipCenter), so that moving
// about does not swing the view and raising the arms does not zoom it.
//
// Depth cues: limbs and joints are shaded tubes whose thickness follows the perspective, drawn far
// to near (nearer limbs over farther ones), over a floor grid with the limbs' shadows straight
// below them. The expert's ghost is drawn in the same view, with the same camera.
//
// Body frame (core/body_frame.hpp): x the person's left to right, y up, z = x cross y, so the
// person faces -z and the sensor stands at -z. The screen is a mirror, as the front view is: the
// person's left is on the screen's left.

#include <array>
#include <span>

#include "core/joints.hpp"
#include "core/skeleton.hpp"
#include "display/geometry.hpp"

namespace tandem::display {

class Renderer;

// The default angle: the camera turned 40 degrees about the vertical from straight in front of
// the person, toward their left, and 12 degrees above the hips looking down, so that motion
// toward the sensor keeps two thirds of its size on screen, motion across keeps three quarters,
// and the floor opens up enough to read the feet.
inline constexpr float kThreeQuarterYawDeg = 40.0f;
inline constexpr float kViewPitchDeg = 12.0f;

// A body-frame point on the screen.
struct ViewPoint {
  Point px;
  float depth = 1;       // metres from the eye along its axis
  float pxPerMetre = 1;  // the perspective's scale at that depth
};

class Camera {
 public:
  // Looks at target from distance metres, turned yawDeg about the vertical (0: straight in front
  // of the person, positive: toward their left) and pitchDeg down. focal 1, centred on (0, 0)
  // until fit().
  static Camera looking(const Vec3& target, float yawDeg, float pitchDeg, float distance) noexcept;
  // Scales and centres the projection so that the points' bounding rectangle fills box.
  void fit(std::span<const Vec3> points, Rect box) noexcept;
  ViewPoint project(const Vec3& p) const noexcept;
  const Vec3& eye() const noexcept { return eye_; }

 private:
  Vec3 eye_ = Vec3::Zero(), right_ = Vec3::UnitX(), up_ = Vec3::UnitY(), forward_ = Vec3::UnitZ();
  float focal_ = 1;
  Point centre_{};
};

// The space the camera frames: the floor's height, the person's size and how far the arms reach,
// from the skeletons shown (the larger of the two), in the body frame. From bone lengths, so it
// stays the same however the person moves; the box it spans holds the arms raised overhead, out
// sideways and forward, so that no pose leaves the figure's panel.
struct Stage {
  float floorY = 0;       // metres
  float stature = 1.75f;  // metres, from the limb lengths (stable however the person moves)
  float shoulderY = 0;    // above floorY, standing: the arms' pivot, metres
  float shoulderHalfWidth = 0;
  float armReach = 0;     // shoulder to hand, metres
};
Stage stageOf(const Skeleton& user, const Skeleton* expert) noexcept;

// The camera for a stage in box at the given angle.
Camera stageCamera(const Stage& stage, Rect box, float yawDeg, float pitchDeg = kViewPitchDeg) noexcept;

// How one figure is drawn: colours per limb (and the joint at its child end; the root takes
// rootColour), with an outline around the whole figure or none.
struct FigureStyle {
  std::span<const Rgba, kLimbCount> limbColour;
  Rgba rootColour;
  bool outline = false;
  Rgba outlineColour{};
};

// The rectangle a figure covers when drawFigure() draws it (its limbs and joints, the head's disc
// and the outline), for checking that it keeps inside its panel.
Rect figureBounds(const Camera& camera, const Skeleton& s) noexcept;

// The floor grid of a stage, under everything else.
void drawFloor(Renderer& r, const Camera& camera, const Stage& stage, Rgba lineColour) noexcept;
// A skeleton's shadow, straight below it on the floor: drawn for every figure before any figure.
void drawShadow(Renderer& r, const Camera& camera, const Stage& stage, const Skeleton& s,
                Rgba colour) noexcept;
// One skeleton: its outline, then its limbs and joints far to near. Allocates nothing.
void drawFigure(Renderer& r, const Camera& camera, const Skeleton& s,
                const FigureStyle& style) noexcept;

}  // namespace tandem::display
