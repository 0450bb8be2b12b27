#pragma once
// A fixed pool of isochronous transfers on one endpoint, in the manner of libfreenect2's
// TransferPool: submission is enabled under a lock, so once cancel() has turned it off no callback
// can resubmit; stopping cancels every transfer and waits for every callback; the buffers, the
// transfers, the pool and the device handle stay alive as long as the kernel may still write
// into them (an owner that cannot wait hands the pool to UsbContext, which frees it once drained).

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "usb_internal.hpp"

namespace tandem::kinect::detail {

class TransferPool {
 public:
  // The stream that consumes the packets. Called on the event thread with the pool's lock held,
  // so that detach() returns only once no call is running.
  struct Owner {
    void* self = nullptr;
    // A completed transfer; returns false when a packet said the device is gone.
    bool (*packets)(void* self, const libusb_transfer& t) noexcept = nullptr;
    void (*gone)(void* self) noexcept = nullptr;
  };

  TransferPool(int transfers, int packetsPerTransfer, int packetSize);
  ~TransferPool();  // frees transfers and buffers: only when nothing is in flight
  TransferPool(const TransferPool&) = delete;
  TransferPool& operator=(const TransferPool&) = delete;

  // Binds the pool to handle and owner, enables submission and submits every transfer. Returns 0,
  // or the libusb error of the first refused submission (the ones before it stay in flight; call
  // cancel()). \pre idle.
  int start(std::shared_ptr<DeviceHandle> handle, std::uint8_t endpoint, Owner owner) noexcept;
  // Turns submission off under the lock, then cancels every transfer in flight.
  void cancel() noexcept;
  // Waits until every callback has returned; pumps libusb's events when called on the event thread
  // (nobody else would). False when transfers are still in flight after limit.
  bool waitIdle(libusb_context* ctx, bool onEventThread, std::chrono::milliseconds limit) noexcept;
  // Resubmits the transfers whose resubmission was refused, while submission is enabled. Returns
  // how many are still missing afterwards. \context event thread or control thread.
  int refill() noexcept;
  // From now on callbacks no longer reach the owner; waits for one that is running.
  void detach() noexcept;
  // Drops the device handle. \pre idle.
  void releaseHandle() noexcept;

  int size() const noexcept { return static_cast<int>(transfers_.size()); }
  int packetSize() const noexcept { return packetSize_; }
  int inFlight() const noexcept;
  bool idle() const noexcept { return inFlight() == 0; }
  bool deviceGone() const noexcept;
  std::uint64_t resubmitFailures() const noexcept;  // submissions refused with anything but
                                                    // NO_DEVICE (start, callback, refill)
  std::uint64_t transferErrors() const noexcept;    // whole-transfer error statuses
  int lastSubmitError() const noexcept;

 private:
  static void LIBUSB_CALL callback(libusb_transfer* t);
  void complete(libusb_transfer* t) noexcept;
  int submitLocked(std::size_t i) noexcept;  // mutex_ held

  std::vector<libusb_transfer*> transfers_;
  std::vector<unsigned char> buffer_;  // transfers x packets x packetSize, allocated once
  int packets_;
  int packetSize_;

  mutable std::mutex mutex_;
  std::condition_variable idle_;
  std::vector<bool> submitted_;  // per transfer: owned by the kernel (or libusb) now
  int inFlight_ = 0;
  bool enabled_ = false;
  bool gone_ = false;
  Owner owner_;
  std::shared_ptr<DeviceHandle> handle_;
  std::uint64_t resubmitFailures_ = 0;
  std::uint64_t transferErrors_ = 0;
  int lastSubmitError_ = 0;
};

}  // namespace tandem::kinect::detail
