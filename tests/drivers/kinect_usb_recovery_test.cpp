// What the field does to a Kinect, against the fake under umockdev (label "usb"): unplugs at any
// moment, slow cancels, refused resubmissions, another Kinect on the same port, many replugs in
// one process; and every counter equal to the faults the fake injected.

#include <atomic>
#include <cerrno>

#include "usb_fixture.hpp"

namespace tandem::kinect {
namespace {

using namespace std::chrono_literals;
using test::FakeKinect;
using test::KinectUsb;
using test::waitFor;

KinectOptions quick() {
  KinectOptions o;
  o.reconnectEvery = 50ms;
  o.motorEvery = 50ms;
  return o;
}

// Takes every frame as it comes, as the frame loop would, so that none is replaced unread.
class Taker {
 public:
  explicit Taker(KinectSensor& s) : s_(s), thread_([this] { run(); }) {}
  ~Taker() {
    quit_.store(true);
    thread_.join();
  }
  int taken() const { return taken_.load(); }

 private:
  void run() {
    DepthImage img;
    img.configure(s_.intrinsics());
    while (!quit_.load()) {
      if (s_.takeLatest(img)) taken_.fetch_add(1);
      std::this_thread::sleep_for(1ms);
    }
  }
  KinectSensor& s_;
  std::atomic<bool> quit_{false};
  std::atomic<int> taken_{0};
  std::thread thread_;
};

TEST_F(KinectUsb, UnpluggedWhileStoppedIsNoticedAndComesBack) {
  auto& fake = addKinect({});
  auto& s = openFirst(quick());
  ASSERT_TRUE(s.start());
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 2; }, 5s));
  s.stop();
  ASSERT_TRUE(waitFor([&] { return s.gravity().has_value(); }, 2s));
  fake.unplug();
  ASSERT_TRUE(waitFor([&] { return s.counters().state == SensorState::Disconnected; }, 3s))
      << "a stopped sensor did not notice the unplug";
  EXPECT_FALSE(s.gravity().has_value()) << "gravity stale while disconnected";
  EXPECT_NE(s.lastFault().find("unplugged"), std::string::npos) << s.lastFault();
  fake.replug();
  ASSERT_TRUE(waitFor([&] { return s.counters().reconnects == 1; }, 3s)) << s.lastFault();
  EXPECT_EQ(s.counters().state, SensorState::Stopped);
  ASSERT_TRUE(waitFor([&] { return s.gravity().has_value(); }, 2s));
  ASSERT_TRUE(s.start()) << s.lastFault();
  const auto [good, bad] = collect(s, 5000ms, 3);
  EXPECT_GE(good, 3);
  EXPECT_EQ(bad, 0);
  EXPECT_FALSE(s.calibrationInvalid());
  s.stop();
}

// Unplugged and back before the upkeep looked: start() finds the dead handle and opens the port
// again (the old file answers ENODEV for good, as usbfs does).
TEST_F(KinectUsb, StartAfterAnUnnoticedReplugReopens) {
  auto& fake = addKinect({});
  auto o = quick();
  o.reconnectEvery = 60s;  // no probe while stopped in this test
  o.motorEvery = 60s;
  auto& s = openFirst(o);
  ASSERT_TRUE(s.start());
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 1; }, 5s));
  s.stop();
  fake.unplug();
  fake.replug();
  EXPECT_EQ(s.counters().state, SensorState::Stopped);
  ASSERT_TRUE(s.start()) << s.lastFault();
  EXPECT_EQ(s.counters().reconnects, 1u);
  const auto [good, bad] = collect(s, 5000ms, 3);
  EXPECT_GE(good, 3);
  EXPECT_EQ(bad, 0);
  s.stop();
}

TEST_F(KinectUsb, StartWhileUnpluggedFailsAndTheReplugResumesStreaming) {
  auto& fake = addKinect({});
  auto& s = openFirst(quick());
  fake.unplug();
  const auto r = s.start();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::Disconnected) << r.error().message;
  EXPECT_EQ(s.counters().state, SensorState::Disconnected);
  fake.replug();
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 3; }, 5s)) << s.lastFault();
  EXPECT_TRUE(waitFor([&] { return s.counters().state == SensorState::Streaming; }, 5s))
      << s.lastFault();
  s.stop();
}

// The unplug lands while stop() waits for its cancelled transfers: they come back NO_DEVICE, stop
// returns at once, the sensor is Disconnected and nothing is left to the context.
TEST_F(KinectUsb, UnplugDuringStop) {
  auto& fake = addKinect({});
  auto o = quick();
  o.cancelTimeout = 5s;
  auto& s = openFirst(o);
  ASSERT_TRUE(s.start());
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 2; }, 5s));
  fake.holdCancels(true);
  const auto t0 = std::chrono::steady_clock::now();
  std::thread stopper([&] { s.stop(); });
  ASSERT_TRUE(waitFor([&] { return fake.heldCancels() > 0; }, 3s));
  fake.unplug();
  stopper.join();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 4s) << "stop() waited past the unplug";
  EXPECT_EQ(fake.heldCancels(), 0u);
  EXPECT_EQ(context().pendingPools(), 0u);
  EXPECT_EQ(s.streamCounters().abandonedPools, 0u);
  ASSERT_TRUE(waitFor([&] { return s.counters().state == SensorState::Disconnected; }, 3s));
  fake.holdCancels(false);
  fake.replug();
  ASSERT_TRUE(waitFor([&] { return s.counters().reconnects == 1; }, 3s)) << s.lastFault();
  ASSERT_TRUE(s.start()) << s.lastFault();
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 4; }, 5s));
  s.stop();
}

// A cancel the device answers only after the sensor's wait: the pool (transfers, buffers, device
// handle) goes to the context and is freed only once the kernel gave every transfer back. Under
// ASan a use after free, under TSan a race, would show here.
TEST_F(KinectUsb, ASlowCancelFreesNothingTheKernelStillHolds) {
  auto& fake = addKinect({});
  auto o = quick();
  o.cancelTimeout = 150ms;
  auto& s = openFirst(o);
  ASSERT_TRUE(s.start());
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 2; }, 5s));
  fake.holdCancels(true);
  s.stop();
  const auto held = fake.heldCancels();
  EXPECT_GT(held, 0u);
  EXPECT_EQ(s.streamCounters().abandonedPools, 1u);
  EXPECT_NE(s.lastFault().find("still in flight"), std::string::npos) << s.lastFault();
  EXPECT_EQ(context().pendingPools(), 1u);
  // It streams again on a fresh pool while the old one waits.
  ASSERT_TRUE(s.start()) << s.lastFault();
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 4; }, 5s));
  // Destroyed with its cancels held: nothing of what the kernel holds may go.
  sensors_.clear();
  EXPECT_EQ(context().pendingPools(), 2u);
  std::this_thread::sleep_for(100ms);
  fake.holdCancels(false);  // now the transfers come back, into pools that still exist
  ASSERT_TRUE(waitFor([&] { return context().pendingPools() == 0; }, 3s));
  EXPECT_EQ(fake.heldCancels(), 0u);
  EXPECT_EQ(UsbContext::leakedPools(), 0u);
}

// The device refuses resubmissions for a while (an EIO from the host controller): each refusal is
// counted, the pool is refilled instead of shrinking, and the stream recovers.
TEST_F(KinectUsb, RefusedResubmissionsAreCountedAndThePoolRefilled) {
  auto& fake = addKinect({});
  auto& s = openFirst(quick());
  ASSERT_TRUE(s.start());
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 2; }, 5s));
  fake.refuseIsoSubmits(16, EIO);
  ASSERT_TRUE(waitFor([&] { return s.streamCounters().submitFailures >= 16; }, 5s));
  const auto after = s.counters().frames;
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= after + 5; }, 5s))
      << "the stream did not recover: " << s.lastFault();
  EXPECT_EQ(s.streamCounters().submitFailures, fake.isoRefused());
  EXPECT_GE(s.streamCounters().refills, 1u);
  EXPECT_EQ(s.counters().state, SensorState::Streaming);
  s.stop();
}

// Refused so long that the stream stalls with transfers missing: it is stopped and started again.
TEST_F(KinectUsb, AStallWithTransfersMissingRestartsTheStream) {
  auto& fake = addKinect({});
  auto o = quick();
  o.stallAfter = 300ms;
  auto& s = openFirst(o);
  ASSERT_TRUE(s.start());
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 2; }, 5s));
  fake.refuseIsoSubmits(1000000, EIO);
  ASSERT_TRUE(waitFor([&] { return s.counters().state == SensorState::Stalled; }, 5s));
  ASSERT_TRUE(waitFor([&] { return s.streamCounters().restarts >= 1; }, 5s));
  fake.refuseIsoSubmits(0, EIO);
  const auto after = s.counters().frames;
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= after + 3; }, 5s)) << s.lastFault();
  ASSERT_TRUE(waitFor([&] { return s.counters().state == SensorState::Streaming; }, 5s));
  EXPECT_EQ(s.streamCounters().submitFailures, fake.isoRefused());
  s.stop();
}

TEST_F(KinectUsb, AnotherKinectOnTheSamePortIsReportedAndItsCalibrationInvalid) {
  auto& fake = addKinect({});
  auto& s = openFirst(quick());
  const auto first = fake.serial();
  ASSERT_TRUE(s.start());
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 2; }, 5s));
  // The same Kinect back: nothing to report.
  fake.unplug();
  ASSERT_TRUE(waitFor([&] { return s.counters().state == SensorState::Disconnected; }, 3s));
  fake.replug();
  ASSERT_TRUE(waitFor([&] { return s.counters().reconnects == 1; }, 3s));
  EXPECT_FALSE(s.calibrationInvalid());
  EXPECT_EQ(s.streamCounters().replacements, 0u);
  // Another one in its place.
  fake.unplug();
  ASSERT_TRUE(waitFor([&] { return s.counters().state == SensorState::Disconnected; }, 3s));
  fake.setSerial("B00099X00000042Z");
  fake.replug();
  ASSERT_TRUE(waitFor([&] { return s.counters().reconnects == 2; }, 3s));
  EXPECT_TRUE(s.calibrationInvalid());
  EXPECT_EQ(s.replacedBy(), "B00099X00000042Z");
  EXPECT_EQ(s.description().serial, "B00099X00000042Z");
  EXPECT_EQ(s.info().serial, first);  // the identity it was opened (and calibrated) with
  EXPECT_EQ(s.streamCounters().replacements, 1u);
  EXPECT_NE(s.lastFault().find("calibration is invalid"), std::string::npos) << s.lastFault();
  EXPECT_NE(s.lastFault().find(first), std::string::npos) << s.lastFault();
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 6; }, 5s));  // and it streams
  s.acknowledgeReplacement();
  EXPECT_FALSE(s.calibrationInvalid());
  s.stop();
}

// Many unplugs and replugs in one process, a third of them at a new address: frames flow after
// each, nothing is left behind.
TEST_F(KinectUsb, ManyUnplugReplugCycles) {
  constexpr int kCycles = 20;
  auto& fake = addKinect({});
  auto& s = openFirst(quick());
  ASSERT_TRUE(s.start());
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 1; }, 5s));
  for (int cycle = 1; cycle <= kCycles; ++cycle) {
    fake.unplug();
    ASSERT_TRUE(waitFor([&] { return s.counters().state == SensorState::Disconnected; }, 3s))
        << "cycle " << cycle;
    if (cycle % 3 == 0) {
      fake.removeFromBus();
      fake.plugBackIn();
    } else {
      fake.replug();
    }
    // Back and streaming (the device must not leave again while the stream starts: a cancel the
    // fake cannot answer after removeFromBus() would then be waited for).
    ASSERT_TRUE(waitFor(
        [&] {
          return s.counters().reconnects == static_cast<std::uint64_t>(cycle) &&
                 s.counters().state == SensorState::Streaming;
        },
        5s))
        << "cycle " << cycle << ": " << s.lastFault();
    const auto frames = s.counters().frames;
    ASSERT_TRUE(waitFor([&] { return s.counters().frames >= frames + 2; }, 5s))
        << "cycle " << cycle << ": " << s.lastFault();
    ASSERT_EQ(s.streamCounters().abandonedPools, 0u) << "cycle " << cycle << ": " << s.lastFault();
  }
  std::printf("%d unplug/replug cycles, %llu frames\n", kCycles,
              static_cast<unsigned long long>(s.counters().frames));
  const auto [good, bad] = collect(s, 5000ms, 3);
  EXPECT_GE(good, 3);
  EXPECT_EQ(bad, 0);
  EXPECT_EQ(context().pendingPools(), 0u);
  EXPECT_FALSE(s.calibrationInvalid());
  s.stop();
}

// Each counter equals the faults injected: one bad packet is one packet error, one frame lost is
// one drop, whichever way the packet went bad.
TEST_F(KinectUsb, CountersEqualTheFaultsInjected) {
  auto& fake = addKinect({});
  auto& s = openFirst(quick());
  ASSERT_TRUE(s.start());
  ASSERT_TRUE(waitFor([&] { return s.counters().frames >= 2; }, 5s));
  Taker taker(s);
  std::uint64_t errors = 0;
  std::uint64_t lostFrames = 0;
  // Waits until the fake has moved two frames past the fault, so that its effect is in.
  auto settle = [&] {
    const auto sent = fake.framesSent() + 3;
    ASSERT_TRUE(waitFor([&] { return fake.framesSent() >= sent; }, 5s));
    std::this_thread::sleep_for(50ms);
  };
  auto check = [&](const char* what) {
    const auto c = s.counters();
    EXPECT_EQ(c.packetErrors, errors) << what;
    EXPECT_EQ(s.streamCounters().lostFrames, lostFrames) << what;
    EXPECT_EQ(c.dropped, lostFrames + s.streamCounters().replaced) << what;
    EXPECT_EQ(s.streamCounters().wrongSize, 0u) << what;
  };
  for (int i = 0; i < 5; ++i) {
    fake.corruptNextMagic();
    settle();
    errors += 1;
  }
  check("bad magic");
  for (int i = 0; i < 3; ++i) {
    fake.failPackets(2);  // the host reports them: two errors, a gap within the resync limit
    settle();
    errors += 2;
  }
  check("iso packet errors");
  fake.losePackets(3);
  settle();
  errors += 3;
  check("3 lost packets");
  for (int i = 0; i < 4; ++i) {
    const auto damaged = fake.framesDamaged();
    fake.losePackets(20);  // beyond the resync limit: each frame it touched is lost
    settle();
    errors += 20;
    lostFrames += fake.framesDamaged() - damaged;
  }
  check("20 lost packets");
  for (const std::uint8_t flag : {kFlagDepthStart, kFlagDepthEnd, kFlagDepthStart}) {
    fake.corruptNextFlag(flag);
    settle();
    errors += 1;
    lostFrames += 1;
  }
  check("corrupt flags");
  // Frames replaced unread depend on the machine's scheduling, not on the faults: reported apart.
  std::printf("frames replaced before the taker came: %llu\n",
              static_cast<unsigned long long>(s.streamCounters().replaced));
  EXPECT_GE(taker.taken(), 20);
  s.stop();
}

}  // namespace
}  // namespace tandem::kinect
