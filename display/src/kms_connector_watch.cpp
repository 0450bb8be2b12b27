#include "kms_connector_watch.hpp"

#include <cstring>

#include "kms_device.hpp"

namespace tandem::display {

Result<bool> ConnectorWatch::probe(MonotonicTime now) {
  if (now - lastProbe_ < kProbeInterval) return true;
  lastProbe_ = now;
  const bool isConnected = connectorConnected(drm_, connectorId_);
  const bool wasConnected = connected_;
  if (wasConnected && !isConnected) ++unplugs_;
  connected_ = isConnected;
  if (wasConnected || !isConnected) return true;
  ++replugs_;
  auto resized = screen_.reconnected();
  if (!resized) {
    connected_ = false;
    return std::unexpected(resized.error());
  }
  // New surfaces at another size: this frame was drawn for the old one.
  return !*resized;
}

Result<Scanout::Outcome> ConnectorWatch::present(MonotonicTime now) {
  dropped_ = true;
  auto keep = probe(now);
  if (!keep) return std::unexpected(keep.error());
  if (!*keep) return Scanout::Outcome{Scanout::Shown::DroppedUnplugged};
  const Scanout::Outcome out = scanout_.present(connected_, now);
  dropped_ = out.shown != Scanout::Shown::Flipped && out.shown != Scanout::Shown::ModeSet;
  if (out.shown != Scanout::Shown::Failed || out.error == 0) return out;
  // A refused commit: the screen went away, or (at the first modeset) atomic is offered but
  // refuses ours: then the mode is set the legacy way from the next frame on.
  if (!connectorConnected(drm_, connectorId_)) {
    connected_ = false;
    ++unplugs_;
    ++failedWhileUnplugged_;
    return Scanout::Outcome{Scanout::Shown::DroppedUnplugged};
  }
  if (std::strcmp(out.what, "modeset") == 0 && screen_.fellBackToLegacy())
    return Scanout::Outcome{Scanout::Shown::DroppedUnplugged};
  return out;
}

}  // namespace tandem::display
