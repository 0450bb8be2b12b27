// The frame path of the libusb transport allocates nothing of its own (DESIGN.md "Memory"): counts
// every heap allocation made on the USB event thread while a fake Kinect streams (label "usb").
// The count is kept only for the event thread, whose identity the driver's own
// UsbContext::onEventThread() tells.

#include <chrono>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "fake_kinect.hpp"
#include "kinect/usb.hpp"

namespace tandem::kinect {
namespace {

using namespace std::chrono_literals;

bool onEventThread(const void* context) {
  return static_cast<const UsbContext*>(context)->onEventThread();
}

TEST(KinectUsbAllocations, StreamingAllocatesNothingBeyondLibusbsUrbs) {
  if (!tandem::test::allocationCountingAvailable())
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
    tandem::test::WatchedThreadAllocations eventThread(onEventThread, ctx->get());
    const auto isoBefore = fake.isoCompleted();
    eventThread.arm();
    const auto before = s.counters().frames;
    std::size_t taken = 0;
    const auto end = std::chrono::steady_clock::now() + 1500ms;
    while (std::chrono::steady_clock::now() < end) {
      taken += s.takeLatest(img) ? 1 : 0;
      std::this_thread::sleep_for(5ms);
    }
    eventThread.disarm();
    const auto frames = s.counters().frames - before;
    const auto transfers = fake.isoCompleted() - isoBefore;
    std::printf("%zu allocations on the event thread for %llu transfers, %llu frames\n",
                eventThread.count(), static_cast<unsigned long long>(transfers),
                static_cast<unsigned long long>(frames));
    EXPECT_GE(frames, 10u);
    EXPECT_GE(taken, 10u);
    // libusb 1.0.26's Linux backend calloc()s the URB list and the URB on every iso (re)submission:
    // exactly 2 per transfer, which the driver cannot avoid short of raw usbfs. Anything of ours
    // (one per frame: +40, one per packet: +10,000) shows above that. The slack covers transfers
    // resubmitted in the window but reaped by the fake outside it.
    EXPECT_LE(eventThread.count(), 2 * transfers + 8)
        << "heap allocations beyond libusb's own on the USB event thread during " << frames
        << " frames";
    // The check can fail: a stall makes the event thread format a fault message, which counts.
    eventThread.arm();
    fake.stallFrames(true);
    const auto stallDeadline = std::chrono::steady_clock::now() + 5s;
    while (s.counters().state != SensorState::Stalled &&
           std::chrono::steady_clock::now() < stallDeadline) {
      std::this_thread::sleep_for(5ms);
    }
    eventThread.disarm();
    EXPECT_EQ(s.counters().state, SensorState::Stalled);
    EXPECT_GT(eventThread.count(), 0u) << "the counter does not see the event thread";
    s.stop();
  }
  test::destroyTestbed(tb);
}

}  // namespace
}  // namespace tandem::kinect
