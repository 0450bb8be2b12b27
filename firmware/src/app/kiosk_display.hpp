#pragma once
// The kiosk's screen (SPEC §10): the attached screen through KMS or the off-screen backend, the
// GLES2 renderer on it, the loop's screen on both, and, off-screen, the tap that writes frames to
// a folder as PNG.
// \context open() on the thread that then runs the loop (it holds the GL context).

#include <memory>
#include <string>

#include "app/png_tap.hpp"
#include "display/kms_backend.hpp"
#include "display/offscreen_backend.hpp"
#include "display/renderer.hpp"
#include "loop/gl_screen.hpp"

namespace tandem::app {

struct DisplayPlan {
  enum class Where : std::uint8_t {
    Attached,               // KMS, or fail
    Offscreen,              // never KMS
    AttachedElseOffscreen,  // KMS when there is a screen, else off-screen (saying why)
  };
  Where where = Where::Attached;
  display::KmsConfig kms;
  display::Size offscreenSize{1280, 720};
  display::RendererOptions renderer;
  std::string pngDir;  // off-screen: the tap's folder ("" : no tap)
};

class KioskDisplay {
 public:
  // Errors start with "screen: " or "renderer: ".
  static Result<std::unique_ptr<KioskDisplay>> open(const DisplayPlan& plan);

  loop::ScreenSink& screen() noexcept { return *screen_; }
  display::Backend& backend() noexcept { return *backend_; }
  display::Renderer& renderer() noexcept { return *renderer_; }
  display::KmsBackend* attached() noexcept { return attached_; }          // null off-screen
  display::OffscreenBackend* offscreen() noexcept { return offscreen_; }  // null on KMS
  PngTap* tap() noexcept { return tap_.get(); }
  // The attached screen in words, or why it was not used (AttachedElseOffscreen).
  const std::string& description() const noexcept { return description_; }
  const std::string& fallbackReason() const noexcept { return fallbackReason_; }

 private:
  KioskDisplay() = default;
  std::unique_ptr<display::Backend> backend_;
  display::KmsBackend* attached_ = nullptr;
  display::OffscreenBackend* offscreen_ = nullptr;
  std::unique_ptr<display::Renderer> renderer_;
  std::unique_ptr<loop::GlScreen> screen_;
  std::unique_ptr<PngTap> tap_;
  std::string description_, fallbackReason_;
};

}  // namespace tandem::app
