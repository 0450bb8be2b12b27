#pragma once
// The kiosk's KMS screen over the fake kernel, for the loop-level screen tests: the KMS backend's
// frame path (display/src/kms_scanout.hpp's scan-out of a 320x180 mode on connector 7, CRTC 9,
// legacy commits) with GL drawn off-screen, over a fake kernel of the test's (tests/display/
// fake_drm.hpp, or a test's wrapper of it with the same ioctl(), eventFd() and vblank()); a test's
// backend adds present() and presentDropped(), where it decides when the display completes a
// flip. Made, drawn on and closed on a render thread, as the kiosk does (startKmsScreen).
// Needs the include folders display/src and tests/display.

#include <memory>
#include <utility>

#include "display/offscreen_backend.hpp"
#include "display/renderer.hpp"
#include "fake_drm.hpp"
#include "kms_commit.hpp"
#include "kms_scanout.hpp"
#include "loop/gl_screen.hpp"
#include "loop/threaded_screen.hpp"
#include "token_buffers.hpp"

namespace tandem::test {

template <class Drm>
class FakeKmsBackend : public display::Backend {
 public:
  FakeKmsBackend(std::unique_ptr<display::OffscreenBackend> gl, Drm& drm)
      : gl_(std::move(gl)),
        drm_(drm),
        scanout_(drm_, buffers_, display::makeLegacyCommit(drm_, target())) {}
  display::Size size() const override { return gl_->size(); }
  Result<void> beginFrame() override { return gl_->beginFrame(); }
  int completionFd() const noexcept override { return drm_.eventFd(); }
  Result<void> onCompletionReady() override {
    if (scanout_.handleEvents(monotonicNow()) != 0) return fail(ErrorCode::Io, "events");
    return {};
  }
  bool presentPending() const noexcept override { return scanout_.pending(monotonicNow()); }

  const Drm& drm() const noexcept { return drm_; }
  const display::Scanout& scanout() const noexcept { return scanout_; }

  static display::ScanoutTarget target() {
    display::ScanoutTarget t;
    t.connectorId = 7;
    t.crtcId = 9;
    t.mode.hdisplay = 320;
    t.mode.vdisplay = 180;
    return t;
  }

 protected:
  std::unique_ptr<display::OffscreenBackend> gl_;
  Drm& drm_;
  display::test::TokenBuffers buffers_;
  display::Scanout scanout_;
};

// The render thread's side: the backend, the renderer and the GlScreen over them.
template <class Backend>
class KmsRenderSide final : public loop::RenderSide {
 public:
  KmsRenderSide(std::unique_ptr<Backend> backend, std::unique_ptr<display::Renderer> renderer)
      : backend_(std::move(backend)), renderer_(std::move(renderer)),
        screen_(*backend_, *renderer_) {}
  loop::ScreenSink& sink() noexcept override { return screen_; }
  Backend& backend() noexcept { return *backend_; }

 private:
  std::unique_ptr<Backend> backend_;
  std::unique_ptr<display::Renderer> renderer_;
  loop::GlScreen screen_;
};

// A render thread drawing on a Backend made over off-screen GL at the mode's size and `drm`; an
// error where off-screen EGL does not work here.
template <class Backend, class Drm>
Result<std::unique_ptr<loop::ThreadedScreen>> startKmsScreen(loop::Clock& clock, Drm& drm) {
  return loop::ThreadedScreen::start(
      clock, [&drm](loop::ThreadedScreen&) -> Result<std::unique_ptr<loop::RenderSide>> {
        auto gl = display::OffscreenBackend::create({320, 180});
        if (!gl) return std::unexpected(gl.error());
        auto backend = std::make_unique<Backend>(std::move(*gl), drm);
        auto renderer = display::Renderer::create(backend->size());
        if (!renderer) return std::unexpected(renderer.error());
        return std::make_unique<KmsRenderSide<Backend>>(std::move(backend), std::move(*renderer));
      });
}

// The backend of a screen started by startKmsScreen.
template <class Backend>
Backend& kmsBackendOf(loop::ThreadedScreen& screen) {
  return static_cast<KmsRenderSide<Backend>&>(screen.side()).backend();
}

}  // namespace tandem::test
