#include "kms_scanout.hpp"

#include <poll.h>
#include <unistd.h>

namespace tandem::display {
namespace {

// drmHandleEvent hands its callback only the event's user data, which carries the flip's
// serial; the Scanout handling events on this thread is named here for the callback's span.
thread_local Scanout* tHandling = nullptr;

void onPageFlip(int, unsigned, unsigned, unsigned, void* userData) {
  if (tHandling != nullptr) tHandling->onFlipEvent(reinterpret_cast<std::uintptr_t>(userData));
}

bool readable(int fd) noexcept {
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, 0) > 0 && (p.revents & POLLIN) != 0;
}

}  // namespace

Scanout::Scanout(DrmIoctl& drm, ScanoutBuffers& buffers,
                 std::unique_ptr<ScanoutCommit> commit) noexcept
    : drm_(drm), buffers_(buffers), commit_(std::move(commit)) {}

Scanout::~Scanout() {
  closeFence();
}

void Scanout::setCommit(std::unique_ptr<ScanoutCommit> commit) noexcept {
  commit_ = std::move(commit);
  needModeset_ = true;
}

void Scanout::giveBack(FlipTracker::Released r) noexcept {
  if (r.first != nullptr) buffers_.release(r.first);
  if (r.second != nullptr) buffers_.release(r.second);
}

void Scanout::closeFence() noexcept {
  if (fence_ >= 0) close(fence_);
  fence_ = -1;
}

bool Scanout::fenceSignalled() const noexcept {
  return fence_ >= 0 && readable(fence_);
}

void Scanout::onFlipEvent(std::uint64_t serial) noexcept {
  const bool ours = tracker_.inFlight() && serial == tracker_.inFlightSerial();
  giveBack(tracker_.completed(serial));
  if (ours) closeFence();
}

int Scanout::handleEvents(MonotonicTime now) noexcept {
  drmEventContext events{};
  events.version = 2;
  events.page_flip_handler = onPageFlip;
  // Each read takes what is queued (libdrm reads up to 1 KiB of events); a few rounds at most.
  for (int round = 0; round < 4 && readable(drm_.eventFd()); ++round) {
    Scanout* const outer = tHandling;
    tHandling = this;
    const int rc = drmHandleEvent(drm_.eventFd(), &events);
    const int err = errno;
    tHandling = outer;
    if (rc != 0) return -err;
  }
  // An overdue flip whose out-fence has signalled is on screen; its event is only late.
  if (tracker_.overdue(now) && fenceSignalled()) {
    giveBack(tracker_.completed(tracker_.inFlightSerial(), true));
    closeFence();
  }
  return 0;
}

void Scanout::dropBuffers() noexcept {
  giveBack(tracker_.forget());
  closeFence();
  needModeset_ = true;
}

Scanout::Outcome Scanout::present(bool connected, MonotonicTime now) noexcept {
  (void)handleEvents(now);  // a late event is taken here too, if the loop did not poll for it
  if (tracker_.inFlight()) {
    if (tracker_.overdue(now)) tracker_.noteOverdue();
    if (now - tracker_.submittedAt() >= kFlipLost && !lostCounted_) {
      ++counters_.lostFlips;
      lostCounted_ = true;
    }
    ++counters_.droppedPending;  // the display still holds both buffers; this frame waits
    return {Shown::DroppedPending};
  }
  if (!connected) {
    ++counters_.droppedUnplugged;
    return {Shown::DroppedUnplugged};
  }
  if (!commit_) return {Shown::Failed, 0, "no mode-setting path"};
  FlipTracker::Buffer bo = buffers_.swapAndLock();
  if (bo == nullptr) return {Shown::Failed, 0, "the swap gave no buffer"};
  const std::uint32_t fb = buffers_.framebuffer(bo);
  if (fb == 0) {
    const int err = errno;
    buffers_.release(bo);
    return {Shown::Failed, -err, "no DRM framebuffer for the buffer"};
  }
  if (needModeset_) {
    if (const int rc = commit_->modeset(fb); rc != 0) {
      buffers_.release(bo);
      return {Shown::Failed, rc, "modeset"};
    }
    giveBack(tracker_.modeset(bo));
    closeFence();
    needModeset_ = false;
    ++counters_.modesets;
    return {Shown::ModeSet};
  }
  int fence = -1;
  if (const int rc = commit_->flip(fb, tracker_.nextSerial(), &fence); rc != 0) {
    buffers_.release(bo);  // never given to the kernel
    return {Shown::Failed, rc, "page flip"};
  }
  tracker_.submitted(bo, now);
  lostCounted_ = false;
  fence_ = fence;
  return {Shown::Flipped};
}

}  // namespace tandem::display
