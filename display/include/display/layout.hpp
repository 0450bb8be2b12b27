#pragma once
// Where things go on each screen, as a function of the frame size only (public so that tests can
// read back the pixels of a known element), and how a skeleton is fitted into its box.

#include "core/skeleton.hpp"
#include "display/geometry.hpp"

namespace tandem::display {

// Everything scales with the frame's height; these fractions are for a 16:9 screen.
struct SessionLayout {
  Rect caption;    // the step caption
  Rect user;       // the user's skeleton
  Rect userLabel;
  Rect expert;     // the expert's skeleton (Beside style)
  Rect expertLabel;
  Rect worstLimb;  // "Watch your left forearm"
  Rect progress;   // the progress bar
  Rect repetitions;  // "3 of 10" at the progress bar's right end (the bar shortened for it)
  Rect legend;     // the colour scale, good to wrong
};
SessionLayout sessionLayout(Size frame, bool expertBeside);

// The result screen's right column: the moment to work on (errorPose) above the history.
struct ResultLayout {
  Rect poseLabel;   // "You (the expert behind you)"
  Rect pose;        // the picture of the main error (empty without errorPose)
  Rect chartLabel;  // "Your sessions, oldest to today"
  Rect chart;
  Rect verdict;     // the trend in words
};
ResultLayout resultLayout(Size frame, bool errorPose);

// Skeletons seen from the front in the body frame: body x to the screen's right, body y up, z
// dropped. The screen acts as a mirror: the person's right hand is on their right.
struct SkeletonFit {
  float scale = 1;      // pixels per metre
  Point originPx;       // where body (0, 0) lands
  Point project(const Vec3& p) const { return {originPx.x + scale * p.x(), originPx.y - scale * p.y()}; }
};

// The extent of a skeleton's joints in the body's x-y plane; joints NotTracked are left out
// unless none is tracked. At least 0.6 m wide and 1.0 m tall about its centre, so that a
// degenerate skeleton is not blown up.
struct Extent {
  float minX = 0, maxX = 0, minY = 0, maxY = 0;
};
Extent extentOf(const Skeleton& s);
Extent merged(const Extent& a, const Extent& b);
// Pixels per metre that fit the extent (with room for the head and the limbs' thickness) in box.
float scaleToFit(const Extent& e, Rect box);
// Centres the extent in box at the given scale. Skeletons that are compared share one scale.
SkeletonFit fitExtent(const Extent& e, Rect box, float scale);

// The limb's radius in pixels for a fit: thick enough to show its colour from 3 m.
float limbRadius(const SkeletonFit& fit);

}  // namespace tandem::display
