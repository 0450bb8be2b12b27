#pragma once
// The seam between the scan-out and the kernel: the DRM ioctls the frame path issues (page flip,
// atomic commit, set CRTC, the connector's state) and the descriptor its events arrive on. The
// card's implementation is drmIoctl on the open device; the tests give a fake kernel that answers
// the same structs and writes real DRM events into a pipe, which libdrm's drmHandleEvent reads.
// Everything here is issued with caller-owned structs: libdrm's allocating wrappers
// (drmModeAtomicCommit duplicates the request, drmModeGetConnector allocates) stay off the path.
// \context The frame-loop thread.

#include <xf86drm.h>

#include <cerrno>

namespace tandem::display {

class DrmIoctl {
 public:
  virtual ~DrmIoctl() = default;
  // 0 on success or -errno, as the kernel answers.
  virtual int ioctl(unsigned long request, void* arg) noexcept = 0;
  // Where the flip events arrive (POLLIN), read by drmHandleEvent.
  virtual int eventFd() const noexcept = 0;
};

class CardIoctl final : public DrmIoctl {
 public:
  explicit CardIoctl(int fd) noexcept : fd_(fd) {}
  int ioctl(unsigned long request, void* arg) noexcept override {
    return drmIoctl(fd_, request, arg) == 0 ? 0 : -errno;
  }
  int eventFd() const noexcept override { return fd_; }

 private:
  int fd_;
};

}  // namespace tandem::display
