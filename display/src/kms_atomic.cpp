// Atomic mode setting (kmscube's drm-atomic.c). Both requests are laid out once, when the commit
// is made for a mode: the modeset (connector, CRTC and the primary plane in full) and the flip
// (the plane's FB_ID and, where the CRTC has it, OUT_FENCE_PTR). A flip only writes the new
// framebuffer id into its slot and issues DRM_IOCTL_MODE_ATOMIC: no allocation per frame (libdrm's
// drmModeAtomicCommit would duplicate and sort the request on every call).

#include <drm_mode.h>

#include <array>

#include "kms_commit.hpp"

namespace tandem::display {

bool AtomicProperties::complete() const noexcept {
  const std::uint32_t all[] = {
      planeId, connectorCrtcId, crtcModeId, crtcActive, planeFbId, planeCrtcId, srcX, srcY, srcW,
      srcH,    crtcX,           crtcY,      crtcW,      crtcH};
  for (std::uint32_t id : all) {
    if (id == 0) return false;
  }
  return true;
}

namespace {

// One request as the ioctl takes it: objects, how many properties each, then the properties
// and their values in object order. Capacity fixed at compile time.
template <std::size_t Objects, std::size_t Props>
struct AtomicRequest {
  std::array<std::uint32_t, Objects> objs{};
  std::array<std::uint32_t, Objects> counts{};
  std::array<std::uint32_t, Props> props{};
  std::array<std::uint64_t, Props> values{};
  std::uint32_t objects = 0, used = 0;

  void object(std::uint32_t id) noexcept {
    objs[objects] = id;
    counts[objects] = 0;
    ++objects;
  }
  // Returns the value's slot, to be rewritten per commit.
  std::size_t add(std::uint32_t prop, std::uint64_t value) noexcept {
    props[used] = prop;
    values[used] = value;
    ++counts[objects - 1];
    return used++;
  }
  drm_mode_atomic ioctlArgs(std::uint32_t flags, std::uint64_t userData) noexcept {
    drm_mode_atomic a{};
    a.flags = flags;
    a.count_objs = objects;
    a.objs_ptr = reinterpret_cast<std::uintptr_t>(objs.data());
    a.count_props_ptr = reinterpret_cast<std::uintptr_t>(counts.data());
    a.props_ptr = reinterpret_cast<std::uintptr_t>(props.data());
    a.prop_values_ptr = reinterpret_cast<std::uintptr_t>(values.data());
    a.user_data = userData;
    return a;
  }
};

class AtomicCommit final : public ScanoutCommit {
 public:
  AtomicCommit(DrmIoctl& drm, const ScanoutTarget& t, const AtomicProperties& p,
               std::uint32_t modeBlob)
      : drm_(drm) {
    modeset_.object(t.connectorId);
    modeset_.add(p.connectorCrtcId, t.crtcId);
    modeset_.object(t.crtcId);
    modeset_.add(p.crtcModeId, modeBlob);
    modeset_.add(p.crtcActive, 1);
    modeset_.object(p.planeId);
    modesetFb_ = modeset_.add(p.planeFbId, 0);
    modeset_.add(p.planeCrtcId, t.crtcId);
    // Source rectangle in 16.16 fixed point, destination in pixels: the whole mode.
    modeset_.add(p.srcX, 0);
    modeset_.add(p.srcY, 0);
    modeset_.add(p.srcW, static_cast<std::uint64_t>(t.mode.hdisplay) << 16);
    modeset_.add(p.srcH, static_cast<std::uint64_t>(t.mode.vdisplay) << 16);
    modeset_.add(p.crtcX, 0);
    modeset_.add(p.crtcY, 0);
    modeset_.add(p.crtcW, t.mode.hdisplay);
    modeset_.add(p.crtcH, t.mode.vdisplay);

    flip_.object(p.planeId);
    flipFb_ = flip_.add(p.planeFbId, 0);
    if (p.crtcOutFencePtr != 0) {
      flip_.object(t.crtcId);
      flip_.add(p.crtcOutFencePtr, reinterpret_cast<std::uintptr_t>(&outFence_));
      hasOutFence_ = true;
    }
  }

  int modeset(std::uint32_t fb) noexcept override {
    modeset_.values[modesetFb_] = fb;
    drm_mode_atomic a = modeset_.ioctlArgs(DRM_MODE_ATOMIC_ALLOW_MODESET, 0);
    return drm_.ioctl(DRM_IOCTL_MODE_ATOMIC, &a);
  }

  int flip(std::uint32_t fb, std::uint64_t userData, int* outFence) noexcept override {
    flip_.values[flipFb_] = fb;
    outFence_ = -1;
    drm_mode_atomic a =
        flip_.ioctlArgs(DRM_MODE_ATOMIC_NONBLOCK | DRM_MODE_PAGE_FLIP_EVENT, userData);
    const int rc = drm_.ioctl(DRM_IOCTL_MODE_ATOMIC, &a);
    *outFence = rc == 0 && hasOutFence_ ? outFence_ : -1;
    return rc;
  }

  bool atomic() const noexcept override { return true; }

 private:
  DrmIoctl& drm_;
  AtomicRequest<3, 13> modeset_;
  AtomicRequest<2, 2> flip_;
  std::size_t modesetFb_ = 0, flipFb_ = 0;
  std::int32_t outFence_ = -1;  // the kernel writes the fence's descriptor here (OUT_FENCE_PTR)
  bool hasOutFence_ = false;
};

}  // namespace

std::unique_ptr<ScanoutCommit> makeAtomicCommit(DrmIoctl& drm, const ScanoutTarget& target,
                                                const AtomicProperties& props,
                                                std::uint32_t modeBlob) {
  return std::make_unique<AtomicCommit>(drm, target, props, modeBlob);
}

}  // namespace tandem::display
