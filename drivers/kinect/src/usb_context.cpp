// The libusb context, hotplug, the event thread, and the pools that outlived their stream.

#include <algorithm>
#include <cstdio>

#include "kinect/usb.hpp"
#include "transfer_pool.hpp"
#include "usb_internal.hpp"

namespace tandem::kinect {

using detail::usbError;

namespace {

std::atomic<std::uint64_t> gLeakedPools{0};

int LIBUSB_CALL onHotplug(libusb_context*, libusb_device*, libusb_hotplug_event, void* user) {
  static_cast<UsbContext*>(user)->requestRescan();
  return 0;  // stay registered
}

}  // namespace

Result<std::shared_ptr<UsbContext>> UsbContext::create() {
  std::shared_ptr<UsbContext> c(new UsbContext());
  const int rc = libusb_init(&c->ctx_);
  if (rc != 0) {
    c->ctx_ = nullptr;
    return fail(ErrorCode::Io, "libusb_init failed: " + usbError(rc));
  }
  if (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) != 0) {
    // Arrivals bring an unplugged sensor back; departures make a stopped one notice at once.
    const int hr = libusb_hotplug_register_callback(
        c->ctx_,
        static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED |
                                          LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
        LIBUSB_HOTPLUG_NO_FLAGS, kVendorMicrosoft, LIBUSB_HOTPLUG_MATCH_ANY,
        LIBUSB_HOTPLUG_MATCH_ANY, onHotplug, c.get(), &c->hotplugHandle_);
    c->hotplug_ = hr == LIBUSB_SUCCESS;
  }
  c->self_ = c;
  c->thread_ = std::thread([raw = c.get()] { raw->run(); });
  c->eventThreadId_ = c->thread_.get_id();
  return c;
}

UsbContext::~UsbContext() {
  quit_.store(true);
  if (hotplug_) libusb_hotplug_deregister_callback(ctx_, hotplugHandle_);  // wakes the loop
  if (thread_.joinable()) thread_.join();
  // Pools still waiting for their transfers: give the kernel a last chance, then keep them for
  // good. Freeing them would hand memory the kernel may still write to the allocator; closing
  // their handles would leave libusb callbacks pointing at freed pools.
  const auto deadline = monotonicNow() + std::chrono::seconds(2);
  for (;;) {
    std::erase_if(pools_, [](const auto& p) { return p->idle(); });
    if (pools_.empty() || monotonicNow() > deadline) break;
    timeval tv{0, 10000};
    libusb_handle_events_timeout_completed(ctx_, &tv, nullptr);
  }
  if (!pools_.empty()) {
    gLeakedPools.fetch_add(pools_.size());
    std::fprintf(stderr,
                 "tandem: %zu Kinect transfer pool(s) still in flight at shutdown: kept, not "
                 "freed, and libusb is left open\n",
                 pools_.size());
    for (auto& p : pools_) new std::shared_ptr<detail::TransferPool>(std::move(p));  // kept
    return;  // libusb_exit would free the context under the transfers
  }
  if (ctx_) libusb_exit(ctx_);
}

std::uint64_t UsbContext::leakedPools() noexcept {
  return gLeakedPools.load();
}

void UsbContext::run() {
  while (!quit_.load(std::memory_order_relaxed)) {
    timeval tv{0, 20000};
    libusb_handle_events_timeout_completed(ctx_, &tv, nullptr);
    const auto now = monotonicNow();
    {
      std::lock_guard lock(sensorsMutex_);
      for (auto* s : sensors_) s->maintain(now);
    }
    reapPools();
    rescan_.store(false, std::memory_order_relaxed);
  }
}

void UsbContext::attach(KinectSensor* s) {
  std::lock_guard lock(sensorsMutex_);
  sensors_.push_back(s);
}

void UsbContext::detach(KinectSensor* s) {
  std::lock_guard lock(sensorsMutex_);
  std::erase(sensors_, s);
}

void UsbContext::adopt(std::shared_ptr<detail::TransferPool> pool) {
  std::lock_guard lock(poolsMutex_);
  pools_.push_back(std::move(pool));
}

void UsbContext::reapPools() noexcept {
  std::vector<std::shared_ptr<detail::TransferPool>> drained;
  {
    std::unique_lock lock(poolsMutex_, std::try_to_lock);
    if (!lock.owns_lock() || pools_.empty()) return;
    for (auto it = pools_.begin(); it != pools_.end();) {
      if ((*it)->idle()) {
        drained.push_back(std::move(*it));
        it = pools_.erase(it);
      } else {
        ++it;
      }
    }
  }
  // Freed here, outside libusb's event handling and the lock: transfers, buffers, and the device
  // handle when this pool held the last reference.
}

std::size_t UsbContext::pendingPools() const {
  std::lock_guard lock(poolsMutex_);
  return pools_.size();
}

Result<std::unique_ptr<KinectSensor>> UsbContext::open(const DeviceDescription& device,
                                                       const KinectOptions& options) {
  // Each sensor holds the context, so the event thread outlives every sensor.
  std::unique_ptr<KinectSensor> s(new KinectSensor(self_.lock(), device, options));
  {
    std::lock_guard lock(s->controlMutex_);
    if (auto r = s->openHandles(); !r) return std::unexpected(r.error());
    s->readDepthParameters();
  }
  attach(s.get());
  return s;
}

}  // namespace tandem::kinect
