#pragma once
// Where the renderer's frames go. A backend owns the EGL display, context and surface; while it
// lives its GLES2 context is current on the thread that created it, so the renderer simply draws.
// \context Every method from the frame-loop thread that created the backend.

#include "core/result.hpp"
#include "display/geometry.hpp"

namespace tandem::display {

class Backend {
 public:
  virtual ~Backend() = default;
  // The size of the frame being drawn now; may change after a screen is replugged (KMS).
  virtual Size size() const = 0;
  // Binds the frame's target and makes the context current. Call before drawing a frame.
  virtual Result<void> beginFrame() = 0;
  // Shows the frame (page flip on vsync) or keeps it for reading back (off-screen). It does not
  // wait for the flip: while presentPending(), the frame loop polls completionFd() for POLLIN with
  // its other descriptors and calls onCompletionReady() when it is readable; no beginFrame() then.
  virtual Result<void> present() = 0;

  // The descriptor that becomes readable when a presented frame reaches the screen; -1 where
  // present() completes at once (off-screen).
  virtual int completionFd() const noexcept { return -1; }
  // Handles the completion events waiting on completionFd(); never blocks.
  virtual Result<void> onCompletionReady() { return {}; }
  // True from present() until its frame is on the screen.
  virtual bool presentPending() const noexcept { return false; }
  // True when the last present() dropped its frame: the display has not completed an earlier
  // flip (KMS: overdue), or no screen is plugged in (KMS: unplugged, or just back at another
  // size): nothing new reached the screen, and the frame loop must not take it for shown (its
  // watchdog is fed only while frames reach the screen).
  virtual bool presentDropped() const noexcept { return false; }
};

}  // namespace tandem::display
