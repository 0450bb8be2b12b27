#include "transfer_pool.hpp"

namespace tandem::kinect::detail {

TransferPool::TransferPool(int transfers, int packetsPerTransfer, int packetSize)
    : transfers_(static_cast<std::size_t>(transfers), nullptr),
      buffer_(static_cast<std::size_t>(transfers) * static_cast<std::size_t>(packetsPerTransfer) *
              static_cast<std::size_t>(packetSize)),
      packets_(packetsPerTransfer),
      packetSize_(packetSize),
      submitted_(static_cast<std::size_t>(transfers), false) {
  for (auto& t : transfers_) t = libusb_alloc_transfer(packetsPerTransfer);
}

TransferPool::~TransferPool() {
  for (auto* t : transfers_) libusb_free_transfer(t);
}

int TransferPool::start(std::shared_ptr<DeviceHandle> handle, std::uint8_t endpoint,
                        Owner owner) noexcept {
  const std::size_t perTransfer =
      static_cast<std::size_t>(packets_) * static_cast<std::size_t>(packetSize_);
  std::lock_guard lock(mutex_);
  handle_ = std::move(handle);
  owner_ = owner;
  gone_ = false;
  enabled_ = true;
  for (std::size_t i = 0; i < transfers_.size(); ++i) {
    libusb_transfer* t = transfers_[i];
    if (!t) return LIBUSB_ERROR_NO_MEM;
    libusb_fill_iso_transfer(t, handle_->get(), endpoint, buffer_.data() + i * perTransfer,
                             static_cast<int>(perTransfer), packets_, callback, this,
                             0);  // no iso timeout: a silent device is caught by the stall check
    libusb_set_iso_packet_lengths(t, static_cast<unsigned>(packetSize_));
    const int rc = submitLocked(i);
    if (rc != 0) {
      if (rc != LIBUSB_ERROR_NO_DEVICE) ++resubmitFailures_;
      return rc;
    }
  }
  return 0;
}

int TransferPool::submitLocked(std::size_t i) noexcept {
  const int rc = libusb_submit_transfer(transfers_[i]);
  if (rc == 0 && !submitted_[i]) {
    submitted_[i] = true;
    ++inFlight_;
  }
  lastSubmitError_ = rc;
  return rc;
}

void TransferPool::cancel() noexcept {
  {
    std::lock_guard lock(mutex_);
    enabled_ = false;  // from here on no callback resubmits
  }
  // Cancelling outside the lock: libusb may complete (and call back) from within the cancel on
  // some backends. A transfer that completes meanwhile answers NOT_FOUND, which is fine.
  for (std::size_t i = 0; i < transfers_.size(); ++i) {
    bool inKernel;
    {
      std::lock_guard lock(mutex_);
      inKernel = submitted_[i];
    }
    if (inKernel) libusb_cancel_transfer(transfers_[i]);
  }
}

bool TransferPool::waitIdle(libusb_context* ctx, bool onEventThread,
                            std::chrono::milliseconds limit) noexcept {
  const auto deadline = monotonicNow() + limit;
  if (onEventThread) {
    while (inFlight() > 0) {
      if (monotonicNow() > deadline) return false;
      timeval tv{0, 10000};
      libusb_handle_events_timeout_completed(ctx, &tv, nullptr);
    }
    return true;
  }
  std::unique_lock lock(mutex_);
  return idle_.wait_until(lock, deadline, [this] { return inFlight_ == 0; });
}

int TransferPool::refill() noexcept {
  std::lock_guard lock(mutex_);
  if (!enabled_ || gone_) return 0;
  int missing = 0;
  for (std::size_t i = 0; i < transfers_.size(); ++i) {
    if (submitted_[i]) continue;
    const int rc = submitLocked(i);
    if (rc == 0) continue;
    ++missing;
    if (rc == LIBUSB_ERROR_NO_DEVICE) {
      gone_ = true;
    } else {
      ++resubmitFailures_;
    }
  }
  return missing;
}

void TransferPool::detach() noexcept {
  std::lock_guard lock(mutex_);
  owner_ = {};
}

void TransferPool::releaseHandle() noexcept {
  std::shared_ptr<DeviceHandle> h;
  {
    std::lock_guard lock(mutex_);
    if (inFlight_ > 0) return;  // still the kernel's: keep the handle open
    h = std::move(handle_);
  }
}  // closed here, outside the lock, when this was the last owner

int TransferPool::inFlight() const noexcept {
  std::lock_guard lock(mutex_);
  return inFlight_;
}

bool TransferPool::deviceGone() const noexcept {
  std::lock_guard lock(mutex_);
  return gone_;
}

std::uint64_t TransferPool::resubmitFailures() const noexcept {
  std::lock_guard lock(mutex_);
  return resubmitFailures_;
}

std::uint64_t TransferPool::transferErrors() const noexcept {
  std::lock_guard lock(mutex_);
  return transferErrors_;
}

int TransferPool::lastSubmitError() const noexcept {
  std::lock_guard lock(mutex_);
  return lastSubmitError_;
}

void LIBUSB_CALL TransferPool::callback(libusb_transfer* t) {
  static_cast<TransferPool*>(t->user_data)->complete(t);
}

void TransferPool::complete(libusb_transfer* t) noexcept {
  std::size_t i = 0;
  while (i < transfers_.size() && transfers_[i] != t) ++i;
  std::lock_guard lock(mutex_);
  bool gone = false;
  switch (t->status) {
    case LIBUSB_TRANSFER_COMPLETED:
      if (owner_.packets && !owner_.packets(owner_.self, *t)) gone = true;
      break;
    case LIBUSB_TRANSFER_NO_DEVICE:
      gone = true;
      break;
    case LIBUSB_TRANSFER_CANCELLED:
      // Ours only after cancel() turned submission off; otherwise it is an unplug as macOS reports
      // it (facts §6.2).
      if (enabled_) gone = true;
      break;
    default:  // error, timeout, stall, overflow: count and resubmit anyway (facts §3.1)
      ++transferErrors_;
      break;
  }
  if (gone && !gone_) {
    gone_ = true;
    if (owner_.gone) owner_.gone(owner_.self);
  }
  if (enabled_ && !gone_) {
    const int rc = libusb_submit_transfer(t);
    lastSubmitError_ = rc;
    if (rc == 0) return;  // still in flight
    if (rc == LIBUSB_ERROR_NO_DEVICE) {
      gone_ = true;
      if (owner_.gone) owner_.gone(owner_.self);
    } else {
      ++resubmitFailures_;  // refill() puts it back
    }
  }
  if (i < submitted_.size() && submitted_[i]) {
    submitted_[i] = false;
    --inFlight_;
  }
  if (inFlight_ == 0) idle_.notify_all();
}

}  // namespace tandem::kinect::detail
