// The frame path of the libusb transport allocates nothing of its own (DESIGN.md "Memory"): counts
// every heap allocation made on the USB event thread while a fake Kinect streams (label "usb").
// This binary replaces malloc and operator new; the count is kept only for the event thread, whose
// identity the driver's own UsbContext::onEventThread() tells.

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <thread>

#include <gtest/gtest.h>

#include "fake_kinect.hpp"
#include "kinect/usb.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TANDEM_COUNT 0
#else
#define TANDEM_COUNT 1
#endif

namespace {
std::atomic<const tandem::kinect::UsbContext*> gContext{nullptr};
std::atomic<bool> gArmed{false};
std::atomic<std::size_t> gEventThreadAllocations{0};

[[maybe_unused]] void note() {
  if (!gArmed.load(std::memory_order_relaxed)) return;
  const auto* c = gContext.load(std::memory_order_relaxed);
  if (c && c->onEventThread()) gEventThreadAllocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#if TANDEM_COUNT
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);
extern "C" void __libc_free(void*);
extern "C" void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  note();
  return __libc_realloc(p, size);
}
extern "C" void free(void* p) {
  __libc_free(p);
}
extern "C" int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
extern "C" void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
void* operator new(std::size_t size) {
  void* p = malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  free(p);
}
void operator delete[](void* p) noexcept {
  free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  free(p);
}
#endif

namespace tandem::kinect {
namespace {

using namespace std::chrono_literals;

TEST(KinectUsbAllocations, StreamingAllocatesNothingBeyondLibusbsUrbs) {
  if (!TANDEM_COUNT)
    GTEST_SKIP() << "allocation counting is off under the sanitizers (they own malloc)";
  UMockdevTestbed* tb = test::createTestbed();
  if (!test::inMockEnvironment()) {
    test::destroyTestbed(tb);
    if (test::tierRequired("usb")) GTEST_FAIL() << "TANDEM_REQUIRE_TIERS names usb: no umockdev";
    GTEST_SKIP() << "not under umockdev-wrapper (libumockdev-preload not loaded)";
  }
  {
    test::FakeKinectConfig config;
    config.withMotor = false;  // accelerometer upkeep uses libusb's allocating sync API
    test::FakeKinect fake(tb, config);
    auto ctx = UsbContext::create();
    ASSERT_TRUE(ctx);
    auto list = (*ctx)->enumerate();
    ASSERT_TRUE(list && list->size() == 1);
    KinectOptions options;
    options.stallAfter = 300ms;
    auto sensor = (*ctx)->open(list->front(), options);
    ASSERT_TRUE(sensor) << sensor.error().message;
    auto& s = **sensor;
    DepthImage img;
    img.configure(s.intrinsics());
    ASSERT_TRUE(s.start());
    const auto deadline = std::chrono::steady_clock::now() + 5s;
    while (s.counters().frames < 3 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(5ms);
    }
    ASSERT_GE(s.counters().frames, 3u) << "the stream did not start";
    gContext.store(ctx->get());
    const auto isoBefore = fake.isoCompleted();
    gArmed.store(true);
    const auto before = s.counters().frames;
    std::size_t taken = 0;
    const auto end = std::chrono::steady_clock::now() + 1500ms;
    while (std::chrono::steady_clock::now() < end) {
      taken += s.takeLatest(img) ? 1 : 0;
      std::this_thread::sleep_for(5ms);
    }
    gArmed.store(false);
    const auto frames = s.counters().frames - before;
    const auto transfers = fake.isoCompleted() - isoBefore;
    std::printf("%zu allocations on the event thread for %llu transfers, %llu frames\n",
                gEventThreadAllocations.load(), static_cast<unsigned long long>(transfers),
                static_cast<unsigned long long>(frames));
    EXPECT_GE(frames, 10u);
    EXPECT_GE(taken, 10u);
    // libusb 1.0.26's Linux backend calloc()s the URB list and the URB on every iso (re)submission:
    // exactly 2 per transfer, which the driver cannot avoid short of raw usbfs. Anything of ours
    // (one per frame: +40, one per packet: +10,000) shows above that. The slack covers transfers
    // resubmitted in the window but reaped by the fake outside it.
    EXPECT_LE(gEventThreadAllocations.load(), 2 * transfers + 8)
        << "heap allocations beyond libusb's own on the USB event thread during " << frames
        << " frames";
    // The check can fail: a stall makes the event thread format a fault message, which counts.
    gArmed.store(true);
    fake.stallFrames(true);
    const auto stallDeadline = std::chrono::steady_clock::now() + 5s;
    while (s.counters().state != SensorState::Stalled &&
           std::chrono::steady_clock::now() < stallDeadline) {
      std::this_thread::sleep_for(5ms);
    }
    gArmed.store(false);
    EXPECT_EQ(s.counters().state, SensorState::Stalled);
    EXPECT_GT(gEventThreadAllocations.load(), 0u) << "the counter does not see the event thread";
    gContext.store(nullptr);
    s.stop();
  }
  test::destroyTestbed(tb);
}

}  // namespace
}  // namespace tandem::kinect
