// The screen unplugged and plugged in again while the kiosk runs, drawn as the kiosk draws it: the
// KMS backend's frame path (the connector watch of display/src/kms_connector_watch.hpp over the
// scan-out of kms_scanout.hpp and the fake kernel of tests/display/fake_drm.hpp), GL drawn
// off-screen, on a render thread (loop/threaded_screen.hpp) the loop hands its frames to. While
// the screen is gone the loop keeps stepping, nothing is shown and the watchdog goes hungry; when
// it is back its mode is set again, a blocking call, on the render thread and never on the
// loop's, and the feeding resumes. Real time (the connector is read once a second on the steady
// clock): about eight seconds.

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "fake_kms_screen.hpp"
#include "kiosk_harness.hpp"
#include "kms_connector_watch.hpp"
#include "loop/frame_loop.hpp"
#include "loop/threaded_screen.hpp"

namespace tandem::loop {
namespace {

constexpr std::int64_t kS = 1'000'000;

// The fake kernel of a screen the test unplugs and plugs in again from its own thread: while it
// is out the connector reads disconnected and every commit is refused (ENODEV); each mode set is
// logged with the thread that set it.
class PluggableDrm final : public display::DrmIoctl {
 public:
  int ioctl(unsigned long request, void* arg) noexcept override {
    const bool plugged = plugged_.load();
    if (request == DRM_IOCTL_MODE_GETCONNECTOR) {
      fake_.connected = plugged;
    } else if (!plugged) {
      return -ENODEV;
    }
    const int rc = fake_.ioctl(request, arg);
    if (rc == 0 && request == DRM_IOCTL_MODE_SETCRTC) {
      std::lock_guard lock(m_);
      modesetThreads_.push_back(std::this_thread::get_id());
    }
    return rc;
  }
  int eventFd() const noexcept override { return fake_.eventFd(); }
  void vblank() noexcept { fake_.vblank(); }  // the render thread's

  void setPlugged(bool plugged) noexcept { plugged_.store(plugged); }
  std::vector<std::thread::id> modesetThreads() {
    std::lock_guard lock(m_);
    return modesetThreads_;
  }

 private:
  display::test::FakeDrm fake_;
  std::atomic<bool> plugged_{true};
  std::mutex m_;
  std::vector<std::thread::id> modesetThreads_;
};

// The KMS frame path over the fake kernel (tests/support/fake_kms_screen.hpp) with its connector
// watch (KmsBackend::present, presentDropped, and its replug: the same mode picked again); the
// display completes each flip at once.
class ReplugKmsBackend final : public test::FakeKmsBackend<PluggableDrm>,
                               public display::ScreenReturn {
 public:
  ReplugKmsBackend(std::unique_ptr<display::OffscreenBackend> gl, PluggableDrm& drm)
      : FakeKmsBackend(std::move(gl), drm),
        watch_(drm_, target().connectorId, scanout_, *this, monotonicNow()) {}
  Result<void> present() override {
    auto out = watch_.present(monotonicNow());
    if (!out) return std::unexpected(out.error());
    if (out->shown == display::Scanout::Shown::Failed) return fail(ErrorCode::Io, out->what);
    drm_.vblank();
    return {};
  }
  bool presentDropped() const noexcept override { return watch_.dropped(); }

  Result<bool> reconnected() override {
    scanout_.setCommit(display::makeLegacyCommit(drm_, target()));
    return false;
  }
  bool fellBackToLegacy() noexcept override { return false; }

 private:
  display::ConnectorWatch watch_;
};

// The loop's clock time of every feed.
class FeedLog final : public WatchdogPort {
 public:
  explicit FeedLog(const Clock& clock) : clock_(clock) { feeds.reserve(4096); }
  void ready() noexcept override {}
  void feed() noexcept override {
    if (feeds.size() < feeds.capacity()) feeds.push_back(clock_.nowUs());
  }
  void stopping() noexcept override {}
  std::size_t fedIn(std::int64_t fromUs, std::int64_t toUs) const {
    return static_cast<std::size_t>(std::count_if(
        feeds.begin(), feeds.end(), [&](std::int64_t t) { return t >= fromUs && t < toUs; }));
  }
  std::vector<std::int64_t> feeds;

 private:
  const Clock& clock_;
};

TEST(ScreenReplug, TheModeIsSetAgainOnTheRenderThreadAndTheWatchdogWaitsForTheScreen) {
  PluggableDrm drm;
  SteadyClock clock;
  auto started = test::startKmsScreen<ReplugKmsBackend>(clock, drm);
  if (!started) GTEST_SKIP() << "no off-screen EGL here: " << started.error().message;
  ThreadedScreen& screen = **started;

  test::StandingReplays replays(clock);
  FeedLog dog(clock);
  replays.ports.screen = &screen;
  replays.ports.watchdog = &dog;
  LoopSettings settings;  // fed while a frame reached the screen within the last second
  auto fl = replays.startLoop(settings);
  ASSERT_TRUE(fl) << fl.error().message;
  const std::thread::id loopThread = std::this_thread::get_id();
  const auto stepUntil = [&](std::int64_t untilUs) {
    while (clock.nowUs() < untilUs) (*fl)->step();
  };

  // Healthy frames first; under emulation the renderer's first frame alone can take seconds.
  const std::int64_t t0 = clock.nowUs();
  while (clock.nowUs() < t0 + kS / 2 ||
         ((*fl)->counters().shown < 2 && clock.nowUs() < t0 + 60 * kS))
    (*fl)->step();
  ASSERT_GE((*fl)->counters().shown, 2u) << "frames did not reach the fake display";
  ASSERT_FALSE(dog.feeds.empty());
  ASSERT_EQ(drm.modesetThreads().size(), 1u) << "the first frame sets the mode";

  // Unplugged for four seconds: a frame in flight may still land in the first; none after.
  drm.setPlugged(false);
  const std::int64_t unpluggedUs = clock.nowUs();
  const std::uint64_t fusedAtUnplug = (*fl)->counters().fused;
  stepUntil(unpluggedUs + 3 * kS / 2);
  const std::uint64_t shownEarly = (*fl)->counters().shown;
  stepUntil(unpluggedUs + 4 * kS);
  EXPECT_EQ((*fl)->counters().shown, shownEarly) << "frames taken for shown with no screen";
  EXPECT_GT((*fl)->counters().fused, fusedAtUnplug + 60) << "the loop stopped taking frames";
  EXPECT_EQ(dog.fedIn(unpluggedUs + settings.watchdogWindowUs + 3 * kS / 2, kNever), 0u)
      << "the watchdog was fed while the screen was unplugged";
  EXPECT_EQ(drm.modesetThreads().size(), 1u) << "a mode set with no screen";

  // Plugged in again: the mode is set once more, then frames are shown and fed again.
  drm.setPlugged(true);
  const std::int64_t repluggedUs = clock.nowUs();
  const std::uint64_t shownAtReplug = (*fl)->counters().shown;
  while (clock.nowUs() < repluggedUs + 10 * kS &&
         (drm.modesetThreads().size() < 2 || dog.fedIn(repluggedUs, kNever) < 2))
    (*fl)->step();
  const std::int64_t backUs = clock.nowUs();
  stepUntil(backUs + kS / 2);
  (*fl)->stop();
  screen.stop();

  const std::vector<std::thread::id> modesets = drm.modesetThreads();
  EXPECT_EQ(modesets.size(), 2u) << "the mode was not set again once the screen was back";
  for (const std::thread::id t : modesets) EXPECT_NE(t, loopThread) << "a mode set on the loop";
  EXPECT_GT((*fl)->counters().shown, shownAtReplug + 2) << "no frame shown once the screen was back";
  EXPECT_GE(dog.fedIn(repluggedUs, kNever), 2u) << "the watchdog was not fed again";
  EXPECT_GE(dog.fedIn(backUs, kNever), 1u) << "the feeding did not go on";
}

}  // namespace
}  // namespace tandem::loop
