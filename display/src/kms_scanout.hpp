#pragma once
// The frame path of the KMS backend (STYLE.md §9): the newest EGL frame is locked, given its
// framebuffer and flipped to without waiting; the flip's completion arrives on the DRM
// descriptor and is handled when the frame loop finds it readable. The buffers the display
// holds are tracked by FlipTracker. Nothing here allocates once the framebuffers are cached
// (tests/display/kms_flip_test.cpp counts it) or blocks: the descriptors are polled with a zero
// timeout before anything reads them.
// \context The frame-loop thread.

#include <chrono>
#include <cstdint>
#include <memory>

#include "kms_commit.hpp"
#include "kms_drm.hpp"
#include "kms_flip_tracker.hpp"

namespace tandem::display {

// The buffers of the scan-out surface: GBM's in the backend, tokens in the tests.
class ScanoutBuffers {
 public:
  virtual ~ScanoutBuffers() = default;
  // Finishes the frame (eglSwapBuffers) and locks its buffer; null when either fails.
  virtual FlipTracker::Buffer swapAndLock() noexcept = 0;
  // Gives a locked buffer back to EGL for drawing.
  virtual void release(FlipTracker::Buffer buffer) noexcept = 0;
  // The buffer's DRM framebuffer, made the first time and cached on it; 0 on failure.
  virtual std::uint32_t framebuffer(FlipTracker::Buffer buffer) noexcept = 0;
};

class Scanout {
 public:
  // No event in this long: the flip is overdue (presentPending() goes false so the loop goes on
  // drawing; those frames are dropped until the flip completes). 250 ms is six refreshes at the
  // slowest mode a screen offers (24 Hz), far beyond any healthy flip, and short enough that a
  // person does not see the loop stop.
  static constexpr std::chrono::milliseconds kFlipTimeout{250};
  // Overdue this long: the flip is counted lost (the display or its driver is wedged). Frames
  // go on being dropped; no mode is set again on the loop's thread (a blocking modeset on a
  // wedged display may never return), and with nothing reaching the screen the loop stops
  // feeding the watchdog.
  static constexpr std::chrono::milliseconds kFlipLost{2000};

  enum class Shown { Flipped, ModeSet, DroppedPending, DroppedUnplugged, Failed };
  struct Outcome {
    Shown shown = Shown::Failed;
    int error = 0;          // -errno of a refused commit; 0 otherwise
    const char* what = "";  // for Failed: which step
  };
  struct Counters {
    std::uint64_t modesets = 0;
    std::uint64_t droppedPending = 0;    // frames drawn while a flip was overdue
    std::uint64_t droppedUnplugged = 0;  // frames drawn while no screen was there
    std::uint64_t lostFlips = 0;         // overdue beyond kFlipLost (each counted once)
  };

  Scanout(DrmIoctl& drm, ScanoutBuffers& buffers, std::unique_ptr<ScanoutCommit> commit) noexcept;
  ~Scanout();
  Scanout(const Scanout&) = delete;
  Scanout& operator=(const Scanout&) = delete;

  // A new way to commit (after a replug: another mode); the next frame sets the mode.
  void setCommit(std::unique_ptr<ScanoutCommit> commit) noexcept;
  void requestModeset() noexcept { needModeset_ = true; }
  // The frame just drawn: shown (modeset or flip submitted), or dropped.
  Outcome present(bool connected, MonotonicTime now) noexcept;
  // Handles the events waiting on the DRM descriptor (and an overdue flip's out-fence); never
  // blocks. 0 or -errno of a failed read.
  int handleEvents(MonotonicTime now) noexcept;
  // A flip in flight and not yet overdue.
  bool pending(MonotonicTime now) const noexcept {
    return tracker_.inFlight() && !tracker_.overdue(now);
  }
  // The surfaces are being destroyed: every buffer is given back; later events are stray.
  void dropBuffers() noexcept;

  int eventFd() const noexcept { return drm_.eventFd(); }
  bool atomic() const noexcept { return commit_ && commit_->atomic(); }
  bool outFenceHeld() const noexcept { return fence_ >= 0; }
  const FlipTracker& tracker() const noexcept { return tracker_; }
  const Counters& counters() const noexcept { return counters_; }

  // libdrm's event handler (the event's user data is the flip's serial).
  void onFlipEvent(std::uint64_t serial) noexcept;

 private:
  void giveBack(FlipTracker::Released r) noexcept;
  void closeFence() noexcept;
  bool fenceSignalled() const noexcept;

  DrmIoctl& drm_;
  ScanoutBuffers& buffers_;
  std::unique_ptr<ScanoutCommit> commit_;
  FlipTracker tracker_{kFlipTimeout};
  int fence_ = -1;  // the out-fence of the flip in flight, where the driver gives one
  bool needModeset_ = true;
  bool lostCounted_ = false;  // the flip in flight was counted in lostFlips
  Counters counters_;
};

}  // namespace tandem::display
