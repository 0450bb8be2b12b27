#pragma once
// The scan-out's connector watched for unplug and replug (SPEC §10, §12), between the KMS
// backend's present() and the scan-out (kms_scanout.hpp). The connector's state is read without
// a probe about once a second and whenever a commit is refused. While the screen is gone frames
// are drawn and dropped; when it is back the backend picks its mode again (ScreenReturn) and the
// next frame sets that mode: a blocking modeset, on the thread that presents (the kiosk's render
// thread, never the frame loop's).
//
// dropped() tells the caller that the frame presented did not reach the screen: no screen, a
// flip overdue, a frame drawn at the size before the replug, a commit refused by a screen going
// away. The loop feeds its watchdog only for frames shown, so a screen left unplugged restarts
// the kiosk as a wedged one does.
// \context the thread that presents.

#include <chrono>
#include <cstdint>

#include "core/result.hpp"
#include "kms_drm.hpp"
#include "kms_scanout.hpp"

namespace tandem::display {

// What the backend does when the screen comes back or refuses an atomic modeset.
class ScreenReturn {
 public:
  virtual ~ScreenReturn() = default;
  // The screen is back: its mode picked again and the scan-out given a commit for it (the next
  // frame sets the mode). True when the surfaces were made again at another size.
  virtual Result<bool> reconnected() = 0;
  // An atomic modeset refused while the screen is there: the mode is set the legacy way from the
  // next frame on. False where the commit was already legacy (nothing to fall back to).
  virtual bool fellBackToLegacy() noexcept = 0;
};

class ConnectorWatch {
 public:
  // How often the connector's state is read while all is well (no probe, no allocation).
  static constexpr std::chrono::seconds kProbeInterval{1};

  ConnectorWatch(DrmIoctl& drm, std::uint32_t connectorId, Scanout& scanout,
                 ScreenReturn& screen, MonotonicTime now) noexcept
      : drm_(drm), connectorId_(connectorId), scanout_(scanout), screen_(screen),
        lastProbe_(now) {}

  // The frame just drawn, to the scan-out or dropped (dropped() then). The outcome is Failed
  // only where the backend has a failure to report (a commit the screen, still there, refused;
  // no buffer from the swap); an error: the screen came back and its mode could not be picked
  // again.
  Result<Scanout::Outcome> present(MonotonicTime now);

  bool dropped() const noexcept { return dropped_; }
  bool connected() const noexcept { return connected_; }
  std::uint64_t unplugs() const noexcept { return unplugs_; }
  std::uint64_t replugs() const noexcept { return replugs_; }
  std::uint64_t failedWhileUnplugged() const noexcept { return failedWhileUnplugged_; }

 private:
  // Reads the connector when a probe is due; false when the frame must be dropped (the screen
  // came back at another size).
  Result<bool> probe(MonotonicTime now);

  DrmIoctl& drm_;
  std::uint32_t connectorId_;
  Scanout& scanout_;
  ScreenReturn& screen_;
  MonotonicTime lastProbe_;
  bool connected_ = true;
  bool dropped_ = false;
  std::uint64_t unplugs_ = 0, replugs_ = 0, failedWhileUnplugged_ = 0;
};

}  // namespace tandem::display
