#pragma once
// The loop's screen on a display backend (KMS or off-screen) with the GLES2 renderer: draws a
// screen, submits it without waiting for the flip (display/backend.hpp), and reports when it is
// on the screen. Failures are counted; the loop goes on.
// \context the loop thread, which holds the backend's context.

#include "display/backend.hpp"
#include "display/renderer.hpp"
#include "loop/loop_ports.hpp"

namespace tandem::loop {

class GlScreen final : public ScreenSink {
 public:
  GlScreen(display::Backend& backend, display::Renderer& renderer)
      : backend_(backend), renderer_(renderer) {}

  bool busy() const noexcept override { return backend_.presentPending(); }
  int completionFd() const noexcept override { return backend_.completionFd(); }
  bool show(const display::Screen& screen) noexcept override {
    if (!backend_.beginFrame()) {
      ++failures_;
      return false;
    }
    renderer_.render(screen, backend_.size());
    if (!backend_.present()) {
      ++failures_;
      return false;
    }
    // A frame dropped (behind an overdue flip, with no screen plugged in) is not on the screen,
    // now or later.
    if (backend_.presentDropped()) return false;
    return !backend_.presentPending();
  }
  bool onCompletion() noexcept override {
    if (!backend_.onCompletionReady()) ++failures_;
    return !backend_.presentPending();
  }
  std::uint64_t failures() const noexcept override { return failures_; }

 private:
  display::Backend& backend_;
  display::Renderer& renderer_;
  std::uint64_t failures_ = 0;
};

}  // namespace tandem::loop
