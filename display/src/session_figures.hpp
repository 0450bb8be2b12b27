#pragma once
// The session screen's figures in the three-quarter view (display/skeleton_view.hpp): the user
// coloured limb by limb and the expert, beside or as a ghost in the same view, on one floor.

#include <array>

#include "core/joints.hpp"
#include "display/layout.hpp"
#include "display/screens.hpp"
#include "display/skeleton_view.hpp"

namespace tandem::display {

class Renderer;

struct SessionFigures {
  const SessionScreen& screen;
  const SessionLayout& layout;
  const std::array<Rgba, kLimbCount>& userColours;
  bool beside = false;  // the expert in a panel of its own
  bool ghost = false;   // the expert behind the user, in the same place
  float u = 1;          // one unit of the screens: 1/720 of the frame's height
};

void drawSessionFigures3d(Renderer& r, const SessionFigures& f) noexcept;

// The cameras drawSessionFigures3d() draws with: the user's in layout.user, the expert's in
// layout.expert when beside (else the user's).
struct SessionCameras {
  Camera user, expert;
};
SessionCameras sessionCameras(const SessionFigures& f) noexcept;

// The result's picture of the main error in box: the user over the expert's ghost in the
// three-quarter view turned to the error, the user's erring limb in the error colour.
void drawErrorPose(Renderer& r, Rect box, const ResultScreen& s, float u) noexcept;
// The camera drawErrorPose() draws with.
Camera errorPoseCamera(Rect box, const ResultScreen& s) noexcept;

}  // namespace tandem::display
