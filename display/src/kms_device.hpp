#pragma once
// What the legacy and atomic paths share (kmscube's drm-common.c): the card, the connector, its
// mode and the CRTC that drives it, the atomic property ids, the connector's state read without
// a probe, and one DRM framebuffer per GBM buffer object, made once and cached on the bo.
// \context The thread that made the backend (the frame loop).

#include <gbm.h>
#include <xf86drmMode.h>

#include <cstdint>
#include <string>

#include "core/result.hpp"
#include "display/kms_backend.hpp"
#include "kms_commit.hpp"
#include "kms_drm.hpp"

namespace tandem::display {

struct KmsDevice {
  KmsConfig config;
  std::string path;
  int fd = -1;
  std::string connector;  // e.g. "HDMI-A-1"
  ScanoutTarget target;
  int crtcIndex = -1;
  drmModeCrtc* savedCrtc = nullptr;  // restored when the device closes

  KmsDevice() = default;
  KmsDevice(const KmsDevice&) = delete;
  KmsDevice& operator=(const KmsDevice&) = delete;
  ~KmsDevice();

  // The configured card, or the first with a screen plugged in; its connector, mode and CRTC.
  Result<void> open(const KmsConfig& config);
  // After a replug: the same size if the screen offers it, else its preferred mode.
  Result<void> pickAgain();
  // Atomic mode setting where the driver offers it: the primary plane and the property ids.
  bool atomicProperties(AtomicProperties& out);

 private:
  Result<void> pickConnectorAndMode(drmModeRes& res);
  Result<void> pickCrtc(drmModeRes& res, drmModeConnector& conn);
};

// The connector's state as the kernel last saw it (no probe, no allocation): connected with at
// least one mode.
bool connectorConnected(DrmIoctl& drm, std::uint32_t connectorId) noexcept;

// The bo's framebuffer, made the first time (with its modifier where it has one) and kept in
// the bo's user data; 0 on failure (errno says why).
std::uint32_t framebufferFor(int fd, gbm_bo* bo) noexcept;

std::string modeName(const drmModeModeInfo& m);

}  // namespace tandem::display
