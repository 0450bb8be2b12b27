#pragma once
// How a framebuffer reaches the screen (kmscube's drm-legacy.c and drm-atomic.c): a blocking
// modeset at start and after a replug, then one non-blocking page flip per frame whose
// completion arrives as a DRM event carrying the caller's user data.
// \context The frame-loop thread.

#include <cstdint>
#include <memory>

#include <xf86drmMode.h>

#include "kms_drm.hpp"

namespace tandem::display {

// What a commit touches; fixed at modeset.
struct ScanoutTarget {
  std::uint32_t connectorId = 0;
  std::uint32_t crtcId = 0;
  drmModeModeInfo mode{};
};

// The property ids an atomic commit sets (0: the object lacks it). outFencePtr is optional.
struct AtomicProperties {
  std::uint32_t planeId = 0;
  std::uint32_t connectorCrtcId = 0;
  std::uint32_t crtcModeId = 0, crtcActive = 0, crtcOutFencePtr = 0;
  std::uint32_t planeFbId = 0, planeCrtcId = 0;
  std::uint32_t srcX = 0, srcY = 0, srcW = 0, srcH = 0;
  std::uint32_t crtcX = 0, crtcY = 0, crtcW = 0, crtcH = 0;
  bool complete() const noexcept;  // every id but the optional out-fence
};

class ScanoutCommit {
 public:
  virtual ~ScanoutCommit() = default;
  // Shows fb now, setting the mode; blocks until it is done. 0 or -errno.
  virtual int modeset(std::uint32_t fb) noexcept = 0;
  // Queues a flip to fb on the next vblank and returns; its event carries userData. Where the
  // driver offers an out-fence, *outFence gets a sync_file descriptor (owned by the caller) that
  // signals when the flip is done; -1 otherwise. 0 or -errno.
  virtual int flip(std::uint32_t fb, std::uint64_t userData, int* outFence) noexcept = 0;
  virtual bool atomic() const noexcept = 0;
};

std::unique_ptr<ScanoutCommit> makeLegacyCommit(DrmIoctl& drm, const ScanoutTarget& target);
// modeBlob: a property blob holding target.mode (made by the caller, who destroys it).
std::unique_ptr<ScanoutCommit> makeAtomicCommit(DrmIoctl& drm, const ScanoutTarget& target,
                                                const AtomicProperties& props,
                                                std::uint32_t modeBlob);

}  // namespace tandem::display
