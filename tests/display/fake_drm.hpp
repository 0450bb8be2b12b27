#pragma once
// A fake kernel behind the scan-out's DrmIoctl seam: it answers the structs the legacy and
// atomic paths issue (SETCRTC, PAGE_FLIP, ATOMIC, GETCONNECTOR) as the kernel would (EBUSY for a
// second flip in flight, an eventfd as the out-fence behind OUT_FENCE_PTR), and at vblank()
// writes a real struct drm_event_vblank into a pipe that libdrm's drmHandleEvent reads. Fixed
// state only: it allocates nothing per frame, so the frame path's allocations can be counted.

#include <drm_mode.h>
#include <fcntl.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>

#include "kms_drm.hpp"

namespace tandem::display::test {

class FakeDrm final : public DrmIoctl {
 public:
  // outFencePropId: the CRTC's OUT_FENCE_PTR property id the atomic path will use (0: none).
  explicit FakeDrm(std::uint32_t fbPropId = 0, std::uint32_t outFencePropId = 0)
      : fbProp_(fbPropId), fenceProp_(outFencePropId) {
    if (pipe2(pipe_, O_CLOEXEC | O_NONBLOCK) != 0) pipe_[0] = pipe_[1] = -1;
  }
  ~FakeDrm() override {
    close(pipe_[0]);
    close(pipe_[1]);
  }

  int ioctl(unsigned long request, void* arg) noexcept override {
    ++ioctls;
    if (request == DRM_IOCTL_MODE_GETCONNECTOR) {
      auto* c = static_cast<drm_mode_get_connector*>(arg);
      c->connection = connected ? 1 : 2;  // DRM_MODE_CONNECTED, DRM_MODE_DISCONNECTED
      c->count_modes = connected ? 3 : 0;
      return 0;
    }
    if (refuseNext != 0) {
      const int rc = refuseNext;
      refuseNext = 0;
      return rc;
    }
    if (request == DRM_IOCTL_MODE_SETCRTC) {
      const auto* c = static_cast<const drm_mode_crtc*>(arg);
      return modesetTo(c->fb_id);
    }
    if (request == DRM_IOCTL_MODE_PAGE_FLIP) {
      const auto* f = static_cast<const drm_mode_crtc_page_flip*>(arg);
      if ((f->flags & DRM_MODE_PAGE_FLIP_EVENT) == 0) return -EINVAL;
      return flipTo(f->fb_id, f->user_data);
    }
    if (request == DRM_IOCTL_MODE_ATOMIC) return atomic(*static_cast<const drm_mode_atomic*>(arg));
    return -ENOTTY;
  }
  int eventFd() const noexcept override { return pipe_[0]; }

  // The vblank: the flip in flight is on screen; its event is queued (unless withEvent is
  // false: a lost event) and its out-fence signalled.
  void vblank(bool withEvent = true) noexcept {
    if (!flipInFlight) return;
    flipInFlight = false;
    scannedOut = pendingFb_;
    if (fence_ >= 0) {
      const std::uint64_t one = 1;
      (void)!write(fence_, &one, sizeof one);
      fence_ = -1;  // the scan-out owns and closes it
    }
    if (withEvent) sendEvent(pendingUserData_);
  }
  // An event as the kernel writes it, with any user data (a stray or duplicated one).
  void sendEvent(std::uint64_t userData) noexcept {
    drm_event_vblank e{};
    e.base.type = DRM_EVENT_FLIP_COMPLETE;
    e.base.length = sizeof e;
    e.user_data = userData;
    e.sequence = ++sequence_;
    (void)!write(pipe_[1], &e, sizeof e);
  }

  bool connected = true;
  int refuseNext = 0;  // -errno the next commit answers
  bool flipInFlight = false;
  std::uint32_t scannedOut = 0;  // the framebuffer on screen
  std::uint32_t lastModesetFb = 0;
  std::uint64_t lastUserData = 0;
  std::uint32_t lastAtomicFlags = 0, lastAtomicObjects = 0, lastAtomicProps = 0;
  int lastFence = -1;
  std::uint64_t modesets = 0, flips = 0, ioctls = 0;

 private:
  int modesetTo(std::uint32_t fb) noexcept {
    // A blocking modeset waits for what is in flight, then shows fb.
    flipInFlight = false;
    scannedOut = lastModesetFb = fb;
    ++modesets;
    return 0;
  }
  int flipTo(std::uint32_t fb, std::uint64_t userData) noexcept {
    if (flipInFlight) return -EBUSY;
    flipInFlight = true;
    pendingFb_ = fb;
    pendingUserData_ = lastUserData = userData;
    ++flips;
    return 0;
  }
  int atomic(const drm_mode_atomic& a) noexcept {
    lastAtomicFlags = a.flags;
    lastAtomicObjects = a.count_objs;
    const auto* counts =
        reinterpret_cast<const std::uint32_t*>(static_cast<std::uintptr_t>(a.count_props_ptr));
    const auto* props =
        reinterpret_cast<const std::uint32_t*>(static_cast<std::uintptr_t>(a.props_ptr));
    const auto* values =
        reinterpret_cast<const std::uint64_t*>(static_cast<std::uintptr_t>(a.prop_values_ptr));
    std::uint32_t total = 0;
    for (std::uint32_t o = 0; o < a.count_objs; ++o) total += counts[o];
    lastAtomicProps = total;
    std::uint32_t fb = 0;
    std::int32_t* fencePtr = nullptr;
    for (std::uint32_t i = 0; i < total; ++i) {
      if (props[i] == fbProp_) fb = static_cast<std::uint32_t>(values[i]);
      if (fenceProp_ != 0 && props[i] == fenceProp_) {
        fencePtr = reinterpret_cast<std::int32_t*>(static_cast<std::uintptr_t>(values[i]));
      }
    }
    if (a.flags & DRM_MODE_ATOMIC_ALLOW_MODESET) return modesetTo(fb);
    if ((a.flags & DRM_MODE_ATOMIC_NONBLOCK) == 0 || (a.flags & DRM_MODE_PAGE_FLIP_EVENT) == 0)
      return -EINVAL;
    const int rc = flipTo(fb, a.user_data);
    if (rc == 0 && fencePtr != nullptr) {
      fence_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
      *fencePtr = fence_;
      lastFence = fence_;
    }
    return rc;
  }

  std::uint32_t fbProp_, fenceProp_;
  int pipe_[2] = {-1, -1};
  std::uint32_t pendingFb_ = 0;
  std::uint64_t pendingUserData_ = 0;
  std::uint32_t sequence_ = 0;
  int fence_ = -1;
};

}  // namespace tandem::display::test
