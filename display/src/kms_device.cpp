#include "kms_device.hpp"

#include <drm_fourcc.h>
#include <drm_mode.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string_view>
#include <vector>

namespace tandem::display {
namespace {

std::string connectorName(const drmModeConnector& c) {
  const char* type = drmModeGetConnectorTypeName(c.connector_type);
  return std::string(type ? type : "Unknown") + "-" + std::to_string(c.connector_type_id);
}

std::uint32_t propertyId(int fd, std::uint32_t object, std::uint32_t type, std::string_view name,
                         std::uint64_t* value = nullptr) {
  drmModeObjectProperties* props = drmModeObjectGetProperties(fd, object, type);
  if (props == nullptr) return 0;
  std::uint32_t id = 0;
  for (std::uint32_t i = 0; i < props->count_props && id == 0; ++i) {
    drmModePropertyRes* p = drmModeGetProperty(fd, props->props[i]);
    if (p != nullptr && name == p->name) {
      id = p->prop_id;
      if (value) *value = props->prop_values[i];
    }
    drmModeFreeProperty(p);
  }
  drmModeFreeObjectProperties(props);
  return id;
}

void destroyFb(gbm_bo* bo, void* data) {
  const auto fb = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(data));
  const int fd = gbm_device_get_fd(gbm_bo_get_device(bo));
  if (fb != 0) drmModeRmFB(fd, fb);
}

}  // namespace

std::string modeName(const drmModeModeInfo& m) {
  return std::to_string(m.hdisplay) + "x" + std::to_string(m.vdisplay) + "@" +
         std::to_string(m.vrefresh);
}

KmsDevice::~KmsDevice() {
  if (savedCrtc != nullptr) {
    drmModeSetCrtc(fd, savedCrtc->crtc_id, savedCrtc->buffer_id, savedCrtc->x, savedCrtc->y,
                   &target.connectorId, 1, &savedCrtc->mode);
    drmModeFreeCrtc(savedCrtc);
  }
  if (fd >= 0) close(fd);
}

Result<void> KmsDevice::open(const KmsConfig& wanted) {
  config = wanted;
  std::vector<std::string> candidates;
  if (!config.device.empty()) {
    candidates.push_back(config.device);
  } else {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/dev/dri", ec)) {
      if (e.path().filename().string().starts_with("card")) candidates.push_back(e.path().string());
    }
    std::sort(candidates.begin(), candidates.end());
    if (candidates.empty()) {
      return fail(
          ErrorCode::Unsupported,
          "no DRM device: /dev/dri has no card* (no screen or no KMS driver on this machine); "
          "use the off-screen backend");
    }
  }
  Error last{ErrorCode::NotFound, ""};
  for (const std::string& candidate : candidates) {
    const int cardFd = ::open(candidate.c_str(), O_RDWR | O_CLOEXEC);
    if (cardFd < 0) {
      const int err = errno;
      if (err == ENOENT)
        last = {ErrorCode::NotFound, "DRM device " + candidate + " does not exist"};
      else if (err == EACCES || err == EPERM)
        last = {ErrorCode::Permission,
                "no permission to open " + candidate + " (add the service user to group 'video')"};
      else
        last = {ErrorCode::Io, "cannot open " + candidate + ": " + std::strerror(err)};
      continue;
    }
    drmModeRes* res = drmModeGetResources(cardFd);
    if (res == nullptr) {
      last = {ErrorCode::Unsupported,
              candidate + " is not a KMS device (no mode-setting resources)"};
      close(cardFd);
      continue;
    }
    fd = cardFd;
    path = candidate;
    auto picked = pickConnectorAndMode(*res);
    drmModeFreeResources(res);
    if (picked) break;
    last = picked.error();
    close(fd);
    fd = -1;
  }
  if (fd < 0) return std::unexpected(last);
  savedCrtc = drmModeGetCrtc(fd, target.crtcId);
  return {};
}

Result<void> KmsDevice::pickAgain() {
  drmModeRes* res = drmModeGetResources(fd);
  if (res == nullptr) return fail(ErrorCode::Io, path + " lost its mode-setting resources");
  const KmsConfig saved = config;
  if (config.mode.width == 0)
    config.mode = {target.mode.hdisplay, target.mode.vdisplay};  // the size drawn at
  auto picked = pickConnectorAndMode(*res);
  if (!picked && saved.mode.width == 0) {
    config.mode = {};
    picked = pickConnectorAndMode(*res);
  }
  config = saved;
  drmModeFreeResources(res);
  return picked;
}

// The configured connector (or the first connected one) and the configured mode (or its
// preferred one).
Result<void> KmsDevice::pickConnectorAndMode(drmModeRes& res) {
  target.crtcId = 0;
  crtcIndex = -1;
  std::string seen;
  for (int i = 0; i < res.count_connectors; ++i) {
    drmModeConnector* c = drmModeGetConnector(fd, res.connectors[i]);
    if (c == nullptr) continue;
    const std::string name = connectorName(*c);
    // Appended piece by piece: GCC 12's -Wrestrict misfires on chained temporaries at -O3.
    if (!seen.empty()) seen += ", ";
    seen += name;
    if (c->connection == DRM_MODE_CONNECTED) seen += " (connected)";
    const bool wanted = config.connector.empty()
                            ? c->connection == DRM_MODE_CONNECTED && c->count_modes > 0
                            : name == config.connector;
    if (!wanted) {
      drmModeFreeConnector(c);
      continue;
    }
    if (c->connection != DRM_MODE_CONNECTED || c->count_modes == 0) {
      drmModeFreeConnector(c);
      return fail(ErrorCode::NotFound,
                  "connector " + name + " on " + path + " has no screen plugged in");
    }
    const drmModeModeInfo* chosen = nullptr;
    std::string modes;
    for (int m = 0; m < c->count_modes; ++m) {
      const drmModeModeInfo& mi = c->modes[m];
      if (!modes.empty()) modes += ' ';
      modes += modeName(mi);
      if (config.mode.width == 0) {
        if (chosen == nullptr || (mi.type & DRM_MODE_TYPE_PREFERRED)) {
          if (chosen == nullptr || !(chosen->type & DRM_MODE_TYPE_PREFERRED)) chosen = &mi;
        }
      } else if (mi.hdisplay == config.mode.width && mi.vdisplay == config.mode.height &&
                 (config.refreshHz == 0 || static_cast<int>(mi.vrefresh) == config.refreshHz) &&
                 chosen == nullptr) {
        chosen = &mi;
      }
    }
    if (chosen == nullptr) {
      drmModeFreeConnector(c);
      return fail(ErrorCode::NotFound,
                  "screen on " + name + " offers no mode " + std::to_string(config.mode.width) +
                      "x" + std::to_string(config.mode.height) + "; it offers: " + modes);
    }
    target.mode = *chosen;
    target.connectorId = c->connector_id;
    connector = name;
    auto crtc = pickCrtc(res, *c);
    drmModeFreeConnector(c);
    return crtc;
  }
  if (!config.connector.empty()) {
    return fail(ErrorCode::NotFound,
                "no connector " + config.connector + " on " + path + " (it has: " + seen + ")");
  }
  return fail(ErrorCode::NotFound, "no screen is plugged in on " + path +
                                       " (connectors: " + (seen.empty() ? "none" : seen) + ")");
}

// The CRTC already driving the connector, else the first one an encoder of it can use.
Result<void> KmsDevice::pickCrtc(drmModeRes& res, drmModeConnector& conn) {
  const auto indexOf = [&](std::uint32_t id) {
    for (int i = 0; i < res.count_crtcs; ++i) {
      if (res.crtcs[i] == id) return i;
    }
    return -1;
  };
  if (conn.encoder_id != 0) {
    if (drmModeEncoder* e = drmModeGetEncoder(fd, conn.encoder_id)) {
      if (e->crtc_id != 0) {
        target.crtcId = e->crtc_id;
        crtcIndex = indexOf(target.crtcId);
      }
      drmModeFreeEncoder(e);
    }
  }
  for (int i = 0; i < conn.count_encoders && target.crtcId == 0; ++i) {
    drmModeEncoder* e = drmModeGetEncoder(fd, conn.encoders[i]);
    if (e == nullptr) continue;
    for (int k = 0; k < res.count_crtcs; ++k) {
      if (e->possible_crtcs & (1u << k)) {
        target.crtcId = res.crtcs[k];
        crtcIndex = k;
        break;
      }
    }
    drmModeFreeEncoder(e);
  }
  if (target.crtcId == 0 || crtcIndex < 0) {
    return fail(ErrorCode::NotFound, "no display controller (CRTC) can drive " + connector);
  }
  return {};
}

bool KmsDevice::atomicProperties(AtomicProperties& q) {
  q = {};
  if (!config.allowAtomic) return false;
  if (drmSetClientCap(fd, DRM_CLIENT_CAP_UNIVERSAL_PLANES, 1) != 0) return false;
  if (drmSetClientCap(fd, DRM_CLIENT_CAP_ATOMIC, 1) != 0) return false;
  if (drmModePlaneRes* planes = drmModeGetPlaneResources(fd)) {
    for (std::uint32_t i = 0; i < planes->count_planes && q.planeId == 0; ++i) {
      drmModePlane* p = drmModeGetPlane(fd, planes->planes[i]);
      if (p == nullptr) continue;
      std::uint64_t type = 0;
      if ((p->possible_crtcs & (1u << crtcIndex)) &&
          propertyId(fd, p->plane_id, DRM_MODE_OBJECT_PLANE, "type", &type) != 0 &&
          type == DRM_PLANE_TYPE_PRIMARY) {
        q.planeId = p->plane_id;
      }
      drmModeFreePlane(p);
    }
    drmModeFreePlaneResources(planes);
  }
  // The ids an atomic commit sets, by object and name (what the kernel calls them).
  struct Wanted {
    std::uint32_t AtomicProperties::*id;
    std::uint32_t objectType;
    const char* name;
  };
  static constexpr Wanted kWanted[] = {
      {&AtomicProperties::connectorCrtcId, DRM_MODE_OBJECT_CONNECTOR, "CRTC_ID"},
      {&AtomicProperties::crtcModeId, DRM_MODE_OBJECT_CRTC, "MODE_ID"},
      {&AtomicProperties::crtcActive, DRM_MODE_OBJECT_CRTC, "ACTIVE"},
      {&AtomicProperties::crtcOutFencePtr, DRM_MODE_OBJECT_CRTC, "OUT_FENCE_PTR"},
      {&AtomicProperties::planeFbId, DRM_MODE_OBJECT_PLANE, "FB_ID"},
      {&AtomicProperties::planeCrtcId, DRM_MODE_OBJECT_PLANE, "CRTC_ID"},
      {&AtomicProperties::srcX, DRM_MODE_OBJECT_PLANE, "SRC_X"},
      {&AtomicProperties::srcY, DRM_MODE_OBJECT_PLANE, "SRC_Y"},
      {&AtomicProperties::srcW, DRM_MODE_OBJECT_PLANE, "SRC_W"},
      {&AtomicProperties::srcH, DRM_MODE_OBJECT_PLANE, "SRC_H"},
      {&AtomicProperties::crtcX, DRM_MODE_OBJECT_PLANE, "CRTC_X"},
      {&AtomicProperties::crtcY, DRM_MODE_OBJECT_PLANE, "CRTC_Y"},
      {&AtomicProperties::crtcW, DRM_MODE_OBJECT_PLANE, "CRTC_W"},
      {&AtomicProperties::crtcH, DRM_MODE_OBJECT_PLANE, "CRTC_H"},
  };
  if (q.planeId != 0) {
    for (const Wanted& w : kWanted) {
      const std::uint32_t object = w.objectType == DRM_MODE_OBJECT_CONNECTOR ? target.connectorId
                                   : w.objectType == DRM_MODE_OBJECT_CRTC    ? target.crtcId
                                                                             : q.planeId;
      q.*w.id = propertyId(fd, object, w.objectType, w.name);
    }
  }
  if (!q.complete()) {
    drmSetClientCap(fd, DRM_CLIENT_CAP_ATOMIC, 0);
    return false;
  }
  return true;
}

bool connectorConnected(DrmIoctl& drm, std::uint32_t connectorId) noexcept {
  // As drmModeGetConnectorCurrent: room for one mode, so the kernel does not probe (a probe
  // reads the EDID: milliseconds), and only the counts and the state come back.
  drm_mode_modeinfo mode{};
  drm_mode_get_connector c{};
  c.connector_id = connectorId;
  c.modes_ptr = reinterpret_cast<std::uintptr_t>(&mode);
  c.count_modes = 1;
  if (drm.ioctl(DRM_IOCTL_MODE_GETCONNECTOR, &c) != 0) return false;
  return c.connection == DRM_MODE_CONNECTED && c.count_modes > 0;
}

std::uint32_t framebufferFor(int fd, gbm_bo* bo) noexcept {
  if (void* data = gbm_bo_get_user_data(bo))
    return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(data));
  std::uint32_t handles[4] = {}, strides[4] = {}, offsets[4] = {};
  std::uint64_t modifiers[4] = {};
  const std::uint64_t modifier = gbm_bo_get_modifier(bo);
  const int planes = gbm_bo_get_plane_count(bo);
  for (int i = 0; i < planes && i < 4; ++i) {
    handles[i] = gbm_bo_get_handle_for_plane(bo, i).u32;
    strides[i] = gbm_bo_get_stride_for_plane(bo, i);
    offsets[i] = gbm_bo_get_offset(bo, i);
    modifiers[i] = modifier;
  }
  const std::uint32_t w = gbm_bo_get_width(bo), h = gbm_bo_get_height(bo),
                      format = gbm_bo_get_format(bo);
  std::uint32_t fb = 0;
  // With the bo's modifier (tiled or compressed scan-out) where it has one, else without.
  const bool withModifier = modifier != DRM_FORMAT_MOD_INVALID &&
                            drmModeAddFB2WithModifiers(fd, w, h, format, handles, strides, offsets,
                                                       modifiers, &fb, DRM_MODE_FB_MODIFIERS) == 0;
  if (!withModifier && drmModeAddFB2(fd, w, h, format, handles, strides, offsets, &fb, 0) != 0)
    return 0;
  gbm_bo_set_user_data(bo, reinterpret_cast<void*>(static_cast<std::uintptr_t>(fb)), destroyFb);
  return fb;
}

}  // namespace tandem::display
