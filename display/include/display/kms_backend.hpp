#pragma once
// The kiosk's backend (SPEC §10, STYLE.md §9 after kmscube): a DRM device, its connected connector
// and a mode, a GBM surface with an EGL window surface on it, one DRM framebuffer per buffer
// object (made once and cached on the bo), and a page flip on vsync per frame: atomic commits
// where the driver offers them (with an out-fence where the CRTC has OUT_FENCE_PTR), legacy page
// flips otherwise. Modesetting stays apart from drawing.
//
// present() submits the flip and returns; the flip's event arrives on completionFd() (the DRM
// descriptor) and onCompletionReady() takes it. The buffer on scan-out stays locked until the
// flip that replaces it has completed. A flip with no event in 250 ms is overdue: presentPending()
// goes false, frames drawn meanwhile are dropped (counted, presentDropped()), and its late event
// completes it as usual. One that never completes leaves the screen wedged: frames go on being
// dropped, no mode is set on the frame loop's thread (a blocking modeset could hang it too), and
// since nothing reaches the screen the loop stops feeding the watchdog: systemd restarts the
// kiosk, which opens the card afresh.
//
// Unplug and replug: the connector's state is read (cheaply, without a probe) about once a second
// and whenever a flip fails. While it is gone, frames are drawn and dropped (counted,
// presentDropped(): the loop's watchdog goes hungry as for a wedged screen); when it is
// back, the mode is set again (the same size if the screen offers it, else its preferred mode,
// and the surfaces are made again at that size).

#include <cstdint>
#include <memory>
#include <string>

#include "display/backend.hpp"

namespace tandem::display {

struct KmsConfig {
  std::string device;     // e.g. "/dev/dri/card0"; empty: the first card with a connected screen
  std::string connector;  // e.g. "HDMI-A-1"; empty: the first connected one
  Size mode{};            // 0x0: the connector's preferred mode
  int refreshHz = 0;      // 0: any refresh at that size
  bool allowAtomic = true;
};

struct KmsCounters {
  std::uint64_t flips = 0;
  std::uint64_t droppedWhileUnplugged = 0;
  std::uint64_t modesets = 0;
  std::uint64_t unplugs = 0;
  std::uint64_t flipTimeouts = 0;             // flips with no event within the timeout
  std::uint64_t lateFlipEvents = 0;           // of those, completed later
  std::uint64_t strayFlipEvents = 0;          // events for no flip in flight (ignored)
  std::uint64_t droppedWhileFlipOverdue = 0;  // frames drawn while a flip was overdue
  std::uint64_t lostFlips = 0;                // overdue beyond 2 s: the mode was set again
  bool atomic = false;
  bool outFence = false;  // atomic flips come with an out-fence
  bool connected = false;
};

class KmsBackend final : public Backend {
 public:
  // Fails with a clear message: no DRM device (Unsupported), permission (Permission), no
  // connected screen or no such connector/mode (NotFound), EGL/GBM failures (Io).
  static Result<std::unique_ptr<KmsBackend>> create(const KmsConfig& config);
  ~KmsBackend() override;
  KmsBackend(const KmsBackend&) = delete;
  KmsBackend& operator=(const KmsBackend&) = delete;

  Size size() const override;
  Result<void> beginFrame() override;
  Result<void> present() override;
  int completionFd() const noexcept override;
  Result<void> onCompletionReady() override;
  bool presentPending() const noexcept override;
  bool presentDropped() const noexcept override;
  KmsCounters counters() const;
  // e.g. "/dev/dri/card0 HDMI-A-1 1920x1080@60 atomic"
  std::string describe() const;

 private:
  KmsBackend();
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace tandem::display
