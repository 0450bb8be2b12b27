// The frame loop on the KMS flip path whose display stops completing flips (a wedged display or
// driver): GlScreen and the real renderer (off-screen GL), the frames handed to the scan-out of
// display/src/kms_scanout.hpp over the fake kernel of tests/display/fake_drm.hpp, whose flip
// events stop coming; on the loop's thread, and as the kiosk draws, on a render thread
// (loop/threaded_screen.hpp). The watchdog must stop being fed (systemd then restarts the kiosk),
// no mode may be set again, none on the loop's thread, and the loop keeps running. Real time (the
// scan-out's timeouts are on the steady clock): about three seconds each.

#include <gtest/gtest.h>
#include <poll.h>

#include <array>
#include <atomic>
#include <chrono>
#include <thread>

#include "fake_kms_screen.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "loop/threaded_screen.hpp"

namespace tandem::loop {
namespace {

constexpr std::int64_t kS = 1'000'000;

using display::test::FakeDrm;

// The KMS frame path over the fake kernel (tests/support/fake_kms_screen.hpp) whose display
// completes each flip at once (its event queued) until wedge() is called, then never again.
class WedgeableKmsBackend final : public test::FakeKmsBackend<FakeDrm> {
 public:
  using FakeKmsBackend::FakeKmsBackend;
  Result<void> present() override {
    const bool wedged = wedged_.load();
    if (wedged && flipsBeforeWedge_ == kNone) flipsBeforeWedge_ = drm_.flips;
    if (modesetThread_ == std::thread::id{}) modesetThread_ = std::this_thread::get_id();
    const auto out = scanout_.present(true, monotonicNow());
    dropped_ = out.shown == display::Scanout::Shown::DroppedPending;
    if (out.shown == display::Scanout::Shown::Failed) return fail(ErrorCode::Io, out.what);
    if (!wedged) drm_.vblank();
    return {};
  }
  bool presentDropped() const noexcept override { return dropped_; }

  void wedge() noexcept { wedged_ = true; }  // from any thread
  // The flips submitted before the first frame presented on a wedged display.
  std::uint64_t flipsBeforeWedge() const noexcept { return flipsBeforeWedge_; }
  // Where the first frame was presented, with its modeset.
  std::thread::id modesetThread() const noexcept { return modesetThread_; }

 private:
  static constexpr std::uint64_t kNone = ~std::uint64_t{0};
  std::atomic<bool> wedged_{false};
  bool dropped_ = false;
  std::uint64_t flipsBeforeWedge_ = kNone;
  std::thread::id modesetThread_{};
};

TEST(WedgedScreen, AFlipThatNeverCompletesStopsTheWatchdogAndSetsNoModeOnTheLoop) {
  auto gl = display::OffscreenBackend::create({320, 180});
  if (!gl) GTEST_SKIP() << "no off-screen EGL here: " << gl.error().message;
  FakeDrm drm;
  WedgeableKmsBackend backend(std::move(*gl), drm);
  auto renderer = display::Renderer::create(backend.size());
  ASSERT_TRUE(renderer) << renderer.error().message;
  GlScreen screen(backend, **renderer);

  SteadyClock clock;
  test::StandingReplays replays(clock);
  test::CountingWatchdog dog(clock);
  replays.ports.screen = &screen;
  replays.ports.watchdog = &dog;
  LoopSettings settings;  // fed while a frame reached the screen within the last second
  auto fl = replays.startLoop(settings);
  ASSERT_TRUE(fl) << fl.error().message;

  // Half a second of healthy frames, and longer until the first one has completed: under
  // emulation the renderer's first frame (its shaders compiled on llvmpipe) alone can take that.
  const std::int64_t t0 = clock.nowUs();
  while (clock.nowUs() < t0 + kS / 2 ||
         (backend.drm().flips < 2 && clock.nowUs() < t0 + 60 * kS))
    (*fl)->step();
  const std::uint64_t flipsHealthy = backend.drm().flips;
  ASSERT_GT(flipsHealthy, 0u) << "frames did not reach the fake display";
  ASSERT_GT(dog.feeds, 0u);
  const std::uint64_t modesets = backend.drm().modesets;
  EXPECT_EQ(modesets, 1u);

  backend.wedge();
  const std::int64_t wedgedUs = clock.nowUs();
  const std::uint64_t fused = (*fl)->counters().fused;
  while (clock.nowUs() < wedgedUs + 3 * kS) (*fl)->step();
  (*fl)->stop();

  EXPECT_EQ(backend.drm().flips, flipsHealthy + 1) << "one flip submitted, never completed";
  EXPECT_EQ(backend.drm().modesets, modesets) << "a mode was set on the loop's thread";
  EXPECT_GT(backend.scanout().counters().droppedPending, 10u) << "the loop stopped drawing";
  EXPECT_EQ(backend.scanout().counters().lostFlips, 1u);
  EXPECT_LE(dog.lastFeedUs, wedgedUs + settings.watchdogWindowUs + kS / 4)
      << "the watchdog was fed while the screen showed nothing";
  EXPECT_GT((*fl)->counters().fused, fused + 60) << "the loop stopped taking sensor frames";
}

// The kiosk's way: the fake KMS backend, the renderer and GlScreen made, drawn on and closed on a
// render thread; the loop hands it frames.
TEST(WedgedScreen, OnTheRenderThreadAFlipThatNeverCompletesStopsTheWatchdog) {
  SteadyClock clock;
  FakeDrm drm;
  auto started = test::startKmsScreen<WedgeableKmsBackend>(clock, drm);
  if (!started) GTEST_SKIP() << "no off-screen EGL here: " << started.error().message;
  ThreadedScreen& screen = **started;
  WedgeableKmsBackend& backend = test::kmsBackendOf<WedgeableKmsBackend>(screen);

  test::StandingReplays replays(clock);
  test::CountingWatchdog dog(clock);
  replays.ports.screen = &screen;
  replays.ports.watchdog = &dog;
  LoopSettings settings;
  auto fl = replays.startLoop(settings);
  ASSERT_TRUE(fl) << fl.error().message;

  const std::int64_t t0 = clock.nowUs();
  while (clock.nowUs() < t0 + kS / 2 ||
         ((*fl)->counters().shown < 2 && clock.nowUs() < t0 + 60 * kS))
    (*fl)->step();
  ASSERT_GE((*fl)->counters().shown, 2u) << "frames did not reach the fake display";
  ASSERT_GT(dog.feeds, 0u);

  backend.wedge();
  const std::int64_t wedgedUs = clock.nowUs();
  const std::uint64_t fused = (*fl)->counters().fused;
  while (clock.nowUs() < wedgedUs + 3 * kS) (*fl)->step();
  (*fl)->stop();
  // The backend is the render thread's and goes with it at stop(): read it once that thread has
  // answered the last frame lent (it then waits for the next, touching nothing), then stop. The
  // answer is taken here, as the loop takes it (busy() stays true until onCompletion()).
  if (screen.busy()) {
    pollfd answer{screen.completionFd(), POLLIN, 0};
    if (::poll(&answer, 1, 5000) > 0) (void)screen.onCompletion();
  }
  EXPECT_FALSE(screen.busy()) << "the render thread did not answer its last frame";
  const std::thread::id modesetThread = backend.modesetThread();
  const auto modesets = backend.drm().modesets, flips = backend.drm().flips;
  const auto flipsBeforeWedge = backend.flipsBeforeWedge();
  const auto droppedPending = backend.scanout().counters().droppedPending;
  const auto lostFlips = backend.scanout().counters().lostFlips;
  screen.stop();

  EXPECT_NE(modesetThread, std::this_thread::get_id()) << "a mode set on the loop";
  EXPECT_EQ(modesets, 1u) << "a mode was set again";
  EXPECT_EQ(flips, flipsBeforeWedge + 1) << "one flip submitted, never completed";
  EXPECT_GT(droppedPending, 10u) << "the loop stopped drawing";
  EXPECT_EQ(lostFlips, 1u);
  EXPECT_LE(dog.lastFeedUs, wedgedUs + settings.watchdogWindowUs + kS / 4)
      << "the watchdog was fed while the screen showed nothing";
  EXPECT_GT((*fl)->counters().fused, fused + 60) << "the loop stopped taking sensor frames";
}

}  // namespace
}  // namespace tandem::loop
