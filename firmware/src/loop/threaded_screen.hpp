#pragma once
// The loop's screen drawn on a render thread of its own (DESIGN.md "Threads"): the thread opens
// the display there (the EGL context is made current on it and nowhere else), and rasterises,
// presents, waits for the flip, sets modes and reads frames back there too, so that no step of
// the loop waits on drawing (on llvmpipe one frame is tens to hundreds of milliseconds).
//
// Hand-over, one frame at a time: show() lends the render thread the screen it is given and
// returns at once; busy() is true from then until onCompletion() has taken the render thread's
// answer from completionFd() (an eventfd the loop polls with its other descriptors). The loop
// fills its next screen only when it is no longer busy, so the lent screen is never written
// while it is drawn: nothing is copied, nothing allocated, and no lock is shared with the render
// thread (one atomic pointer each way and two eventfds).
//
// Under the simulated clock a frame in flight holds the time as a sensor's rendering does
// (loop/clock.hpp): drawing takes no simulated time, as when the loop drew itself. The hold is
// lock-free (Clock::hold): show() shares no lock with the sensors' threads, one of which may be
// off the processor while holding it.
//
// The answer is true only when the frame reached the screen: a frame dropped behind an overdue
// flip, or a failed one, answers false; a renderer that hangs never answers. Either way the
// loop's watchdog, fed only while frames reach the screen, goes hungry and systemd restarts the
// kiosk.
// \context start() and stop() from the control thread; the ScreenSink methods from the loop
// thread; wake() from any thread; the side's methods on the render thread only.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>

#include "core/result.hpp"
#include "loop/loop_ports.hpp"

namespace tandem::loop {

// The render thread's side: made there by the opener, used and destroyed there.
class RenderSide {
 public:
  virtual ~RenderSide() = default;
  // Draws and presents on this thread, as it would on the loop's (GlScreen).
  virtual ScreenSink& sink() noexcept = 0;
  // Runs whenever the thread is woken (wake(), a frame handed over) before it draws, and once
  // more before the side is closed: e.g. the frame now shown read back for the PNG tap.
  virtual void betweenFrames() noexcept {}
};

class ThreadedScreen final : public ScreenSink {
 public:
  // Runs on the render thread, given the screen it will serve (e.g. for wake()).
  using Opener = std::function<Result<std::unique_ptr<RenderSide>>(ThreadedScreen&)>;

  // Starts the render thread and returns once open() has run on it; its error is returned as is.
  static Result<std::unique_ptr<ThreadedScreen>> start(Clock& clock, Opener open);
  ~ThreadedScreen() override;  // stop()
  ThreadedScreen(const ThreadedScreen&) = delete;
  ThreadedScreen& operator=(const ThreadedScreen&) = delete;

  // Lets the frame in flight finish (its flip waited for at most a flip's timeout), runs the
  // side's betweenFrames() a last time, closes the side on the render thread and joins it.
  void stop() noexcept;

  bool busy() const noexcept override { return inFlight_; }
  int completionFd() const noexcept override { return doneFd_; }
  // Lends screen to the render thread until busy() is false; never true (the answer comes later).
  bool show(const display::Screen& screen) noexcept override;
  bool onCompletion() noexcept override;
  // Frames that failed to draw or present, and hand-overs refused (the render thread stopped).
  std::uint64_t failures() const noexcept override;

  // The render thread runs the side's betweenFrames() soon; never blocks.
  void wake() noexcept;
  // What the opener made; only what is safe from other threads may be read through it.
  RenderSide& side() noexcept { return *side_; }
  // Frames the render thread answered, those of them on the screen (relaxed: for reports).
  std::uint64_t answered() const noexcept { return answered_.load(std::memory_order_relaxed); }
  std::uint64_t shownFrames() const noexcept { return shown_.load(std::memory_order_relaxed); }

 private:
  explicit ThreadedScreen(Clock& clock) : clock_(clock) {}
  void run(const Opener& open) noexcept;
  bool draw(ScreenSink& sink, const display::Screen& screen, bool& woken) noexcept;

  Clock& clock_;
  int wakeFd_ = -1;  // the loop (or anyone) to the render thread
  int doneFd_ = -1;  // the render thread to the loop: a frame answered
  std::atomic<const display::Screen*> lent_{nullptr};
  std::atomic<bool> lastShown_{false};  // the answer: published before doneFd_ is written
  std::atomic<bool> quit_{false};
  std::atomic<int> opened_{0};  // 0: opening, 1: open, -1: failed (openError_ says why)
  Error openError_{ErrorCode::Io, ""};
  std::atomic<bool> running_{false};  // the render thread is there to answer
  std::atomic<std::uint64_t> drawFailures_{0};
  std::atomic<std::uint64_t> answered_{0}, shown_{0};
  std::uint64_t refused_ = 0;  // loop thread only
  bool inFlight_ = false;      // loop thread only
  std::unique_ptr<RenderSide> side_;
  std::thread thread_;
};

}  // namespace tandem::loop
