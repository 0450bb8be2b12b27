// Legacy mode setting (kmscube's drm-legacy.c): SETCRTC for the mode, PAGE_FLIP with an event
// per frame. The structs are the ones drmModeSetCrtc and drmModePageFlip fill, issued through
// the DrmIoctl seam.

#include <drm_mode.h>

#include "kms_commit.hpp"

namespace tandem::display {
namespace {

class LegacyCommit final : public ScanoutCommit {
 public:
  LegacyCommit(DrmIoctl& drm, const ScanoutTarget& target) : drm_(drm), target_(target) {}

  int modeset(std::uint32_t fb) noexcept override {
    drm_mode_crtc crtc{};
    crtc.set_connectors_ptr = reinterpret_cast<std::uintptr_t>(&target_.connectorId);
    crtc.count_connectors = 1;
    crtc.crtc_id = target_.crtcId;
    crtc.fb_id = fb;
    crtc.mode_valid = 1;
    static_assert(sizeof crtc.mode == sizeof target_.mode);
    __builtin_memcpy(&crtc.mode, &target_.mode, sizeof crtc.mode);
    return drm_.ioctl(DRM_IOCTL_MODE_SETCRTC, &crtc);
  }

  int flip(std::uint32_t fb, std::uint64_t userData, int* outFence) noexcept override {
    *outFence = -1;  // legacy flips have no out-fence
    drm_mode_crtc_page_flip flip{};
    flip.crtc_id = target_.crtcId;
    flip.fb_id = fb;
    flip.flags = DRM_MODE_PAGE_FLIP_EVENT;
    flip.user_data = userData;
    return drm_.ioctl(DRM_IOCTL_MODE_PAGE_FLIP, &flip);
  }

  bool atomic() const noexcept override { return false; }

 private:
  DrmIoctl& drm_;
  ScanoutTarget target_;
};

}  // namespace

std::unique_ptr<ScanoutCommit> makeLegacyCommit(DrmIoctl& drm, const ScanoutTarget& target) {
  return std::make_unique<LegacyCommit>(drm, target);
}

}  // namespace tandem::display
