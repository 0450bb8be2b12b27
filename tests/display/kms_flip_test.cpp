// The KMS flip path without a screen (there is no DRM device where these tests run, and no vkms):
// the scan-out's legacy and atomic commits, its FlipTracker and libdrm's own drmHandleEvent,
// against a fake kernel behind the DrmIoctl seam (fake_drm.hpp) whose events are real DRM event
// structs in a pipe. What the fake cannot show: GBM and EGL on a real card, a driver's actual
// timing of events and fences (SPEC §10).

#include <fcntl.h>
#include <gtest/gtest.h>

#include <array>
#include <chrono>

#include "alloc_counter.hpp"
#include "fake_drm.hpp"
#include "kms_commit.hpp"
#include "kms_device.hpp"
#include "kms_scanout.hpp"

namespace tandem::display {
namespace {

using namespace std::chrono_literals;
using Shown = Scanout::Shown;

constexpr std::uint32_t kFbProp = 31, kOutFenceProp = 47;

// Four buffers as a GBM surface has them: locked by the swap, released by the scan-out.
class FakeBuffers final : public ScanoutBuffers {
 public:
  FlipTracker::Buffer swapAndLock() noexcept override {
    ++swaps;
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      const std::size_t i = (next_ + k) % slots_.size();
      if (!locked[i]) {
        locked[i] = true;
        next_ = i + 1;
        return &slots_[i];
      }
    }
    return nullptr;  // all four held: the surface has nothing to draw into
  }
  void release(FlipTracker::Buffer b) noexcept override {
    const std::size_t i = index(b);
    if (!locked[i]) ++doubleReleases;
    locked[i] = false;
    ++releases;
  }
  std::uint32_t framebuffer(FlipTracker::Buffer b) noexcept override {
    return 100 + static_cast<std::uint32_t>(index(b));
  }
  std::size_t index(FlipTracker::Buffer b) const noexcept {
    return static_cast<std::size_t>(static_cast<const int*>(b) - slots_.data());
  }
  int lockedCount() const noexcept {
    int n = 0;
    for (bool l : locked) n += l ? 1 : 0;
    return n;
  }
  static std::uint32_t fbOf(std::size_t i) { return 100 + static_cast<std::uint32_t>(i); }

  std::array<bool, 4> locked{};
  std::uint64_t swaps = 0, releases = 0, doubleReleases = 0;

 private:
  std::array<int, 4> slots_{};
  std::size_t next_ = 0;
};

ScanoutTarget target() {
  ScanoutTarget t;
  t.connectorId = 7;
  t.crtcId = 9;
  t.mode.hdisplay = 1920;
  t.mode.vdisplay = 1080;
  t.mode.vrefresh = 60;
  return t;
}

AtomicProperties atomicProps(bool outFence) {
  AtomicProperties p;
  p.planeId = 11;
  p.connectorCrtcId = 20;
  p.crtcModeId = 21;
  p.crtcActive = 22;
  p.crtcOutFencePtr = outFence ? kOutFenceProp : 0;
  p.planeFbId = kFbProp;
  p.planeCrtcId = 32;
  p.srcX = 33, p.srcY = 34, p.srcW = 35, p.srcH = 36;
  p.crtcX = 37, p.crtcY = 38, p.crtcW = 39, p.crtcH = 40;
  return p;
}

bool fdOpen(int fd) {
  return fd >= 0 && fcntl(fd, F_GETFD) != -1;
}

struct Rig {
  explicit Rig(bool atomic, bool outFence = false)
      : drm(kFbProp, outFence ? kOutFenceProp : 0),
        scanout(drm, buffers,
                atomic ? makeAtomicCommit(drm, target(), atomicProps(outFence), 5)
                       : makeLegacyCommit(drm, target())) {}
  test::FakeDrm drm;
  FakeBuffers buffers;
  Scanout scanout;
};

// The first frame sets the mode, the second is flipped to and is then in flight.
bool modesetThenFlip(Rig& r, MonotonicTime t) {
  return r.scanout.present(true, t).shown == Shown::ModeSet &&
         r.scanout.present(true, t).shown == Shown::Flipped;
}

class Flip : public ::testing::TestWithParam<bool> {};  // param: atomic

TEST_P(Flip, FirstFrameSetsTheModeThenEachFrameFlipsAndReleasesOnItsEvent) {
  Rig r(GetParam());
  const auto t0 = monotonicNow();
  ASSERT_EQ(r.scanout.present(true, t0).shown, Shown::ModeSet);
  EXPECT_EQ(r.drm.lastModesetFb, FakeBuffers::fbOf(0));
  EXPECT_FALSE(r.scanout.pending(t0));
  EXPECT_EQ(r.buffers.lockedCount(), 1);  // the one on screen

  ASSERT_EQ(r.scanout.present(true, t0).shown, Shown::Flipped);
  EXPECT_TRUE(r.scanout.pending(t0));
  EXPECT_TRUE(r.drm.flipInFlight);
  EXPECT_EQ(r.drm.lastUserData, r.scanout.tracker().inFlightSerial());
  // Until its event: both the buffer on screen and the one flipped to stay locked.
  EXPECT_TRUE(r.buffers.locked[0]);
  EXPECT_TRUE(r.buffers.locked[1]);
  ASSERT_EQ(r.scanout.handleEvents(t0 + 5ms), 0);  // nothing readable yet: returns at once
  EXPECT_TRUE(r.scanout.pending(t0 + 5ms));
  EXPECT_TRUE(r.buffers.locked[0]);

  r.drm.vblank();
  ASSERT_EQ(r.scanout.handleEvents(t0 + 16ms), 0);
  EXPECT_FALSE(r.scanout.pending(t0 + 16ms));
  EXPECT_FALSE(r.buffers.locked[0]) << "the buffer replaced on screen goes back to EGL";
  EXPECT_TRUE(r.buffers.locked[1]) << "the buffer now on screen stays locked";
  EXPECT_EQ(r.drm.scannedOut, FakeBuffers::fbOf(1));
  EXPECT_EQ(r.scanout.tracker().counters().flips, 1u);
  EXPECT_EQ(r.buffers.doubleReleases, 0u);
  EXPECT_EQ(r.scanout.atomic(), GetParam());
}

TEST_P(Flip, ALateEventAfterTheTimeoutCompletesTheFlipAndNothingIsReleasedEarly) {
  Rig r(GetParam());
  const auto t0 = monotonicNow();
  ASSERT_TRUE(modesetThenFlip(r, t0));

  const auto late = t0 + Scanout::kFlipTimeout + 50ms;
  EXPECT_FALSE(r.scanout.pending(late)) << "an overdue flip no longer holds the frame loop";
  // Frames drawn meanwhile are dropped: no swap, and the display keeps both of its buffers.
  const std::uint64_t swaps = r.buffers.swaps;
  EXPECT_EQ(r.scanout.present(true, late).shown, Shown::DroppedPending);
  EXPECT_EQ(r.scanout.present(true, late + 16ms).shown, Shown::DroppedPending);
  EXPECT_EQ(r.buffers.swaps, swaps);
  EXPECT_TRUE(r.buffers.locked[0]) << "still on scan-out: must not go back to EGL";
  EXPECT_TRUE(r.buffers.locked[1]) << "flip in flight: the display may read it at any vblank";
  EXPECT_EQ(r.scanout.tracker().counters().timeouts, 1u) << "counted once per flip";
  EXPECT_EQ(r.scanout.counters().droppedPending, 2u);

  // The event comes at last: it lands on live state and completes the flip as usual.
  r.drm.vblank();
  ASSERT_EQ(r.scanout.handleEvents(late + 40ms), 0);
  EXPECT_FALSE(r.buffers.locked[0]);
  EXPECT_TRUE(r.buffers.locked[1]);
  EXPECT_EQ(r.scanout.tracker().counters().lateEvents, 1u);
  EXPECT_EQ(r.scanout.tracker().counters().strayEvents, 0u);
  // And the next frame flips normally.
  EXPECT_EQ(r.scanout.present(true, late + 50ms).shown, Shown::Flipped);
  EXPECT_EQ(r.buffers.doubleReleases, 0u);
}

TEST_P(Flip, AnEventForNoFlipInFlightIsIgnored) {
  Rig r(GetParam());
  const auto t0 = monotonicNow();
  ASSERT_TRUE(modesetThenFlip(r, t0));
  const std::uint64_t serial = r.scanout.tracker().inFlightSerial();
  r.drm.sendEvent(serial + 1000);  // not ours
  ASSERT_EQ(r.scanout.handleEvents(t0 + 1ms), 0);
  EXPECT_TRUE(r.scanout.pending(t0 + 1ms));
  EXPECT_TRUE(r.buffers.locked[0]);
  EXPECT_EQ(r.scanout.tracker().counters().strayEvents, 1u);
  r.drm.vblank();
  r.drm.sendEvent(serial);  // the same event twice
  ASSERT_EQ(r.scanout.handleEvents(t0 + 16ms), 0);
  EXPECT_EQ(r.scanout.tracker().counters().flips, 1u);
  EXPECT_EQ(r.scanout.tracker().counters().strayEvents, 2u);
  EXPECT_EQ(r.buffers.doubleReleases, 0u);
}

// A flip event that never comes (a wedged display or driver): frames go on being dropped, the
// loop's thread sets no mode (a blocking modeset may hang on such a display), the flip is counted
// lost once, and an event that comes at last still completes it on live state.
TEST_P(Flip, AFlipEventThatNeverComesSetsNoModeAndKeepsDroppingFrames) {
  Rig r(GetParam());
  const auto t0 = monotonicNow();
  ASSERT_TRUE(modesetThenFlip(r, t0));
  const std::uint64_t serial = r.scanout.tracker().inFlightSerial();
  const std::uint64_t modesets = r.drm.modesets, ioctls = r.drm.ioctls;
  for (int k = 1; k <= 300; ++k) {  // ten seconds of frames at 30 Hz
    const auto t = t0 + std::chrono::milliseconds(33 * k);
    EXPECT_EQ(r.scanout.present(true, t).shown, Shown::DroppedPending) << "frame " << k;
  }
  EXPECT_EQ(r.drm.modesets, modesets) << "a mode was set on the loop's thread";
  EXPECT_EQ(r.drm.ioctls, ioctls) << "the wedged display was sent commits";
  EXPECT_EQ(r.scanout.counters().lostFlips, 1u);
  EXPECT_EQ(r.scanout.counters().droppedPending, 300u);
  EXPECT_TRUE(r.buffers.locked[0]) << "still on scan-out";
  EXPECT_TRUE(r.buffers.locked[1]) << "flip in flight";
  r.drm.vblank();
  ASSERT_EQ(r.scanout.handleEvents(t0 + 11s), 0);
  EXPECT_EQ(r.scanout.tracker().inFlightSerial() == serial && r.scanout.tracker().inFlight(),
            false);
  EXPECT_EQ(r.buffers.lockedCount(), 1);
  EXPECT_EQ(r.scanout.present(true, t0 + 11s).shown, Shown::Flipped);
  EXPECT_EQ(r.buffers.doubleReleases, 0u);
}

TEST_P(Flip, ARefusedFlipGivesItsBufferBackAndKeepsTheScreen) {
  Rig r(GetParam());
  const auto t0 = monotonicNow();
  ASSERT_EQ(r.scanout.present(true, t0).shown, Shown::ModeSet);
  r.drm.refuseNext = -EINVAL;
  const Scanout::Outcome out = r.scanout.present(true, t0);
  EXPECT_EQ(out.shown, Shown::Failed);
  EXPECT_EQ(out.error, -EINVAL);
  EXPECT_FALSE(r.scanout.pending(t0));
  EXPECT_EQ(r.buffers.lockedCount(), 1);
  EXPECT_TRUE(r.buffers.locked[0]);
}

TEST_P(Flip, NothingIsSwappedOrCommittedWhileUnplugged) {
  Rig r(GetParam());
  const auto t0 = monotonicNow();
  ASSERT_EQ(r.scanout.present(true, t0).shown, Shown::ModeSet);
  const std::uint64_t ioctls = r.drm.ioctls, swaps = r.buffers.swaps;
  EXPECT_EQ(r.scanout.present(false, t0).shown, Shown::DroppedUnplugged);
  EXPECT_EQ(r.drm.ioctls, ioctls);
  EXPECT_EQ(r.buffers.swaps, swaps);
  EXPECT_EQ(r.scanout.counters().droppedUnplugged, 1u);
}

TEST_P(Flip, DroppingTheSurfacesGivesEveryBufferBackAndLaterEventsAreStray) {
  Rig r(GetParam());
  const auto t0 = monotonicNow();
  ASSERT_TRUE(modesetThenFlip(r, t0));
  r.scanout.dropBuffers();
  EXPECT_EQ(r.buffers.lockedCount(), 0);
  r.drm.vblank();
  ASSERT_EQ(r.scanout.handleEvents(t0 + 16ms), 0);
  EXPECT_EQ(r.scanout.tracker().counters().strayEvents, 1u);
  EXPECT_EQ(r.buffers.doubleReleases, 0u);
  EXPECT_EQ(r.scanout.present(true, t0 + 20ms).shown, Shown::ModeSet)
      << "new surfaces: the mode is set again";
}

// Per presented frame: the present, the kernel's vblank, the event handled. After the first
// round of the four buffers (framebuffers cached), nothing is allocated.
TEST_P(Flip, APresentedFrameAllocatesNothing) {
  if (!::tandem::test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  Rig r(GetParam(), GetParam());
  auto t = monotonicNow();
  ASSERT_EQ(r.scanout.present(true, t).shown, Shown::ModeSet);
  for (int i = 0; i < 8; ++i) {  // warm-up
    ASSERT_EQ(r.scanout.present(true, t).shown, Shown::Flipped);
    r.drm.vblank();
    ASSERT_EQ(r.scanout.handleEvents(t), 0);
  }
  constexpr int kFrames = 1000;
  int flipped = 0;
  std::size_t allocations = 0;
  {
    ::tandem::test::AllocationCounter counter;
    for (int i = 0; i < kFrames; ++i) {
      t += 16ms;
      flipped += r.scanout.present(true, t).shown == Shown::Flipped ? 1 : 0;
      r.drm.vblank();
      (void)r.scanout.handleEvents(t + 1ms);
      (void)connectorConnected(r.drm, 7);
    }
    allocations = counter.count();
  }
  EXPECT_EQ(flipped, kFrames);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(r.scanout.tracker().counters().flips, static_cast<std::uint64_t>(kFrames + 8));
}

INSTANTIATE_TEST_SUITE_P(LegacyAndAtomic, Flip, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& i) {
                           return i.param ? "Atomic" : "Legacy";
                         });

TEST(AtomicFlip, TheRequestIsLaidOutOnceAndCarriesTheFramebufferAndTheSerial) {
  Rig r(true, true);
  const auto t0 = monotonicNow();
  ASSERT_EQ(r.scanout.present(true, t0).shown, Shown::ModeSet);
  EXPECT_EQ(r.drm.lastAtomicFlags, static_cast<std::uint32_t>(DRM_MODE_ATOMIC_ALLOW_MODESET));
  EXPECT_EQ(r.drm.lastAtomicObjects, 3u);  // connector, CRTC, plane
  EXPECT_EQ(r.drm.lastAtomicProps, 13u);
  ASSERT_EQ(r.scanout.present(true, t0).shown, Shown::Flipped);
  EXPECT_EQ(r.drm.lastAtomicFlags,
            static_cast<std::uint32_t>(DRM_MODE_ATOMIC_NONBLOCK | DRM_MODE_PAGE_FLIP_EVENT));
  EXPECT_EQ(r.drm.lastAtomicObjects, 2u);  // the plane's FB_ID, the CRTC's OUT_FENCE_PTR
  EXPECT_EQ(r.drm.lastAtomicProps, 2u);
  EXPECT_EQ(r.drm.lastUserData, r.scanout.tracker().inFlightSerial());
}

TEST(AtomicFlip, WithoutOutFencePtrTheFlipIsThePlaneAlone) {
  Rig r(true, false);
  const auto t0 = monotonicNow();
  ASSERT_TRUE(modesetThenFlip(r, t0));
  EXPECT_EQ(r.drm.lastAtomicObjects, 1u);
  EXPECT_FALSE(r.scanout.outFenceHeld());
}

TEST(AtomicFlip, TheOutFenceIsHeldUntilTheFlipCompletesThenClosed) {
  Rig r(true, true);
  const auto t0 = monotonicNow();
  ASSERT_TRUE(modesetThenFlip(r, t0));
  const int fence = r.drm.lastFence;
  ASSERT_TRUE(fdOpen(fence));
  EXPECT_TRUE(r.scanout.outFenceHeld());
  r.drm.vblank();
  ASSERT_EQ(r.scanout.handleEvents(t0 + 16ms), 0);
  EXPECT_FALSE(r.scanout.outFenceHeld());
  EXPECT_FALSE(fdOpen(fence)) << "the fence's descriptor is not leaked";
}

TEST(AtomicFlip, AnOverdueFlipWhoseFenceSignalledIsCompletedByTheFence) {
  Rig r(true, true);
  const auto t0 = monotonicNow();
  ASSERT_TRUE(modesetThenFlip(r, t0));
  const std::uint64_t serial = r.scanout.tracker().inFlightSerial();
  r.drm.vblank(false);  // scanned out, fence signalled, the event late
  ASSERT_EQ(r.scanout.handleEvents(t0 + 16ms), 0);
  EXPECT_TRUE(r.scanout.pending(t0 + 16ms)) << "before the timeout only the event completes a flip";
  const auto late = t0 + Scanout::kFlipTimeout + 1ms;
  ASSERT_EQ(r.scanout.handleEvents(late), 0);
  EXPECT_FALSE(r.scanout.tracker().inFlight());
  EXPECT_EQ(r.scanout.tracker().counters().fenceCompletions, 1u);
  EXPECT_FALSE(r.buffers.locked[0]);
  EXPECT_TRUE(r.buffers.locked[1]);
  r.drm.sendEvent(serial);  // the event after all
  ASSERT_EQ(r.scanout.handleEvents(late + 1ms), 0);
  EXPECT_EQ(r.scanout.tracker().counters().strayEvents, 1u);
  EXPECT_EQ(r.buffers.doubleReleases, 0u);
}

TEST(Connector, StateIsReadFromTheKernelsAnswer) {
  test::FakeDrm drm;
  EXPECT_TRUE(connectorConnected(drm, 7));
  drm.connected = false;
  EXPECT_FALSE(connectorConnected(drm, 7));
}

}  // namespace
}  // namespace tandem::display
