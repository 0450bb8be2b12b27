// KMS/GBM backend (SPEC §10, STYLE.md §9), split as kmscube is: kms_device.cpp (card, connector,
// mode, CRTC, framebuffer per bo), kms_legacy.cpp and kms_atomic.cpp (how a frame reaches the
// screen), kms_scanout.cpp (the non-blocking flip and its completion), kms_connector_watch.cpp
// (the connector watched for unplug and replug). Here: EGL on a GBM surface.

#include "display/kms_backend.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES2/gl2.h>
#include <gbm.h>
#include <xf86drm.h>
#include <xf86drmMode.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <vector>

#include "egl_util.hpp"
#include "kms_connector_watch.hpp"
#include "kms_device.hpp"
#include "kms_scanout.hpp"

namespace tandem::display {
namespace {


}  // namespace

struct KmsBackend::State final : ScanoutBuffers, ScreenReturn {
  KmsDevice dev;  // first in, last out: the card closes after everything made on it
  CardIoctl drm{-1};
  std::uint32_t modeBlob = 0;
  AtomicProperties atomicProps;
  bool atomicOffered = false;

  gbm_device* gbm = nullptr;
  gbm_surface* surface = nullptr;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLConfig eglConfig = nullptr;
  EGLContext context = EGL_NO_CONTEXT;
  EGLSurface eglSurface = EGL_NO_SURFACE;
  std::unique_ptr<Scanout> scanout;
  std::unique_ptr<ConnectorWatch> watch;  // unplug and replug

  ~State() override;
  Result<void> makeSurfaces();
  void dropSurfaces();
  std::unique_ptr<ScanoutCommit> makeCommit();
  Result<bool> reconnected() override;
  bool fellBackToLegacy() noexcept override;

  FlipTracker::Buffer swapAndLock() noexcept override {
    if (!eglSwapBuffers(display, eglSurface)) return nullptr;
    return gbm_surface_lock_front_buffer(surface);
  }
  void release(FlipTracker::Buffer bo) noexcept override {
    gbm_surface_release_buffer(surface, static_cast<gbm_bo*>(bo));
  }
  std::uint32_t framebuffer(FlipTracker::Buffer bo) noexcept override {
    return framebufferFor(dev.fd, static_cast<gbm_bo*>(bo));
  }
};

KmsBackend::State::~State() {
  if (display != EGL_NO_DISPLAY)
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  dropSurfaces();
  scanout.reset();
  if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
  if (display != EGL_NO_DISPLAY) eglTerminate(display);
  if (gbm) gbm_device_destroy(gbm);
  if (modeBlob) drmModeDestroyPropertyBlob(dev.fd, modeBlob);
}

Result<void> KmsBackend::State::makeSurfaces() {
  const drmModeModeInfo& mode = dev.target.mode;
  surface = gbm_surface_create(gbm, mode.hdisplay, mode.vdisplay, GBM_FORMAT_XRGB8888,
                               GBM_BO_USE_SCANOUT | GBM_BO_USE_RENDERING);
  if (surface == nullptr)
    return fail(ErrorCode::Io, "GBM cannot make a " + modeName(mode) + " scan-out surface");
  eglSurface = eglCreatePlatformWindowSurface(display, eglConfig, surface, nullptr);
  if (eglSurface == EGL_NO_SURFACE)
    return fail(ErrorCode::Io, egl::lastError("eglCreatePlatformWindowSurface"));
  if (!eglMakeCurrent(display, eglSurface, eglSurface, context))
    return fail(ErrorCode::Io, egl::lastError("eglMakeCurrent"));
  if (scanout) scanout->requestModeset();
  return {};
}

void KmsBackend::State::dropSurfaces() {
  if (display != EGL_NO_DISPLAY && eglSurface != EGL_NO_SURFACE) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
    eglDestroySurface(display, eglSurface);
  }
  eglSurface = EGL_NO_SURFACE;
  if (surface != nullptr) {
    if (scanout) scanout->dropBuffers();  // every locked bo back before the surface goes
    gbm_surface_destroy(surface);
  }
  surface = nullptr;
}

// Atomic where the driver offers it (with a mode blob for this mode), legacy otherwise.
std::unique_ptr<ScanoutCommit> KmsBackend::State::makeCommit() {
  if (atomicOffered) {
    if (modeBlob) drmModeDestroyPropertyBlob(dev.fd, modeBlob);
    modeBlob = 0;
    if (drmModeCreatePropertyBlob(dev.fd, &dev.target.mode, sizeof dev.target.mode, &modeBlob) ==
        0) {
      return makeAtomicCommit(drm, dev.target, atomicProps, modeBlob);
    }
    atomicOffered = false;
    drmSetClientCap(dev.fd, DRM_CLIENT_CAP_ATOMIC, 0);
  }
  return makeLegacyCommit(drm, dev.target);
}

// The screen is back: the same size if it offers it, else its preferred mode and new surfaces.
Result<bool> KmsBackend::State::reconnected() {
  const drmModeModeInfo before = dev.target.mode;
  if (auto picked = dev.pickAgain(); !picked) return std::unexpected(picked.error());
  if (atomicOffered) atomicOffered = dev.atomicProperties(atomicProps);
  scanout->setCommit(makeCommit());
  if (dev.target.mode.hdisplay == before.hdisplay && dev.target.mode.vdisplay == before.vdisplay)
    return false;
  dropSurfaces();
  if (auto ok = makeSurfaces(); !ok) return std::unexpected(ok.error());
  return true;
}

bool KmsBackend::State::fellBackToLegacy() noexcept {
  if (!atomicOffered) return false;
  atomicOffered = false;
  drmSetClientCap(dev.fd, DRM_CLIENT_CAP_ATOMIC, 0);
  scanout->setCommit(makeLegacyCommit(drm, dev.target));
  return true;
}

KmsBackend::KmsBackend() : s_(std::make_unique<State>()) {}
KmsBackend::~KmsBackend() = default;

Result<std::unique_ptr<KmsBackend>> KmsBackend::create(const KmsConfig& config) {
  std::unique_ptr<KmsBackend> b(new KmsBackend());
  State& s = *b->s_;
  if (auto opened = s.dev.open(config); !opened) return std::unexpected(opened.error());
  s.drm = CardIoctl(s.dev.fd);
  s.atomicOffered = s.dev.atomicProperties(s.atomicProps);

  s.gbm = gbm_create_device(s.dev.fd);
  if (s.gbm == nullptr) return fail(ErrorCode::Io, "GBM cannot open " + s.dev.path);
  s.display = eglGetPlatformDisplay(EGL_PLATFORM_GBM_KHR, s.gbm, nullptr);
  if (s.display == EGL_NO_DISPLAY || !eglInitialize(s.display, nullptr, nullptr)) {
    return fail(ErrorCode::Io, egl::lastError("EGL on GBM (" + s.dev.path + ")"));
  }
  if (!eglBindAPI(EGL_OPENGL_ES_API))
    return fail(ErrorCode::Io, egl::lastError("eglBindAPI(GLES)"));
  // The config whose native visual is the scan-out format.
  const EGLint want[] = {EGL_SURFACE_TYPE,
                         EGL_WINDOW_BIT,
                         EGL_RENDERABLE_TYPE,
                         EGL_OPENGL_ES2_BIT,
                         EGL_RED_SIZE,
                         8,
                         EGL_GREEN_SIZE,
                         8,
                         EGL_BLUE_SIZE,
                         8,
                         EGL_NONE};
  EGLint count = 0;
  eglChooseConfig(s.display, want, nullptr, 0, &count);
  std::vector<EGLConfig> configs(static_cast<std::size_t>(std::max(count, 0)));
  if (count > 0) eglChooseConfig(s.display, want, configs.data(), count, &count);
  for (EGLConfig c : configs) {
    EGLint visual = 0;
    if (eglGetConfigAttrib(s.display, c, EGL_NATIVE_VISUAL_ID, &visual) &&
        visual == GBM_FORMAT_XRGB8888) {
      s.eglConfig = c;
      break;
    }
  }
  if (s.eglConfig == nullptr)
    return fail(ErrorCode::Unsupported, "no EGL config scans out as XRGB8888 on " + s.dev.path);
  const EGLint ctx[] = {EGL_CONTEXT_CLIENT_VERSION, 2, EGL_NONE};
  s.context = eglCreateContext(s.display, s.eglConfig, EGL_NO_CONTEXT, ctx);
  if (s.context == EGL_NO_CONTEXT)
    return fail(ErrorCode::Io, egl::lastError("eglCreateContext(GLES2)"));
  s.scanout = std::make_unique<Scanout>(s.drm, s, s.makeCommit());
  if (auto ok = s.makeSurfaces(); !ok) return std::unexpected(ok.error());
  s.watch = std::make_unique<ConnectorWatch>(s.drm, s.dev.target.connectorId, *s.scanout, s,
                                             monotonicNow());
  return b;
}

Size KmsBackend::size() const {
  return {s_->dev.target.mode.hdisplay, s_->dev.target.mode.vdisplay};
}

Result<void> KmsBackend::beginFrame() {
  if (!eglMakeCurrent(s_->display, s_->eglSurface, s_->eglSurface, s_->context)) {
    return fail(ErrorCode::Io, egl::lastError("eglMakeCurrent"));
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, s_->dev.target.mode.hdisplay, s_->dev.target.mode.vdisplay);
  return {};
}

Result<void> KmsBackend::present() {
  State& s = *s_;
  auto out = s.watch->present(monotonicNow());
  if (!out) return std::unexpected(out.error());
  if (out->shown != Scanout::Shown::Failed) return {};
  if (out->error == 0)
    return fail(ErrorCode::Io, std::string("KMS on ") + s.dev.connector + ": " + out->what + " (" +
                                   egl::lastError("eglSwapBuffers") + ")");
  return fail(ErrorCode::Io, std::string(out->what) + " on " + s.dev.connector +
                                 " failed: " + std::strerror(-out->error));
}

int KmsBackend::completionFd() const noexcept {
  return s_->dev.fd;
}

Result<void> KmsBackend::onCompletionReady() {
  if (const int rc = s_->scanout->handleEvents(monotonicNow()); rc != 0) {
    return fail(ErrorCode::Io,
                "reading the flip events of " + s_->dev.path + ": " + std::strerror(-rc));
  }
  return {};
}

bool KmsBackend::presentPending() const noexcept {
  return s_->scanout->pending(monotonicNow());
}

bool KmsBackend::presentDropped() const noexcept {
  return s_->watch->dropped();
}

KmsCounters KmsBackend::counters() const {
  const State& s = *s_;
  const FlipTracker::Counters& t = s.scanout->tracker().counters();
  const Scanout::Counters& c = s.scanout->counters();
  KmsCounters k;
  k.flips = t.flips;
  k.droppedWhileUnplugged = c.droppedUnplugged + s.watch->failedWhileUnplugged();
  k.modesets = c.modesets;
  k.unplugs = s.watch->unplugs();
  k.flipTimeouts = t.timeouts;
  k.lateFlipEvents = t.lateEvents;
  k.strayFlipEvents = t.strayEvents;
  k.droppedWhileFlipOverdue = c.droppedPending;
  k.lostFlips = c.lostFlips;
  k.atomic = s.scanout->atomic();
  k.outFence = s.scanout->atomic() && s.atomicProps.crtcOutFencePtr != 0;
  k.connected = s.watch->connected();
  return k;
}

std::string KmsBackend::describe() const {
  const State& s = *s_;
  return s.dev.path + " " + s.dev.connector + " " + modeName(s.dev.target.mode) +
         (s.scanout->atomic() ? " atomic" : " legacy");
}

}  // namespace tandem::display
