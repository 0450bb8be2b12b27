// The loop's screen on a render thread (loop/threaded_screen.hpp): the hand-over of a frame and
// its answer through the eventfd, the side opened, used and closed on the render thread, a slow
// or hung renderer that never makes the loop wait (and, hung, stops the watchdog), a frame
// dropped behind an overdue flip answered as not shown, and no allocation on the loop's side.
// Label workers: the tsan preset runs it under ThreadSanitizer.

#include <gtest/gtest.h>
#include <poll.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "alloc_counter.hpp"
#include "demo/scripted_input.hpp"
#include "kiosk_harness.hpp"
#include "loop/frame_loop.hpp"
#include "loop/threaded_screen.hpp"
#include "sources/replay_source.hpp"

namespace tandem::loop {
namespace {

using namespace std::chrono_literals;
constexpr std::int64_t kS = 1'000'000;

// A gate the test opens: the fake renderer waits at it while it is shut.
class Gate {
 public:
  void shut() {
    std::lock_guard lock(m_);
    open_ = false;
  }
  void open() {
    {
      std::lock_guard lock(m_);
      open_ = true;
    }
    cv_.notify_all();
  }
  void pass() {
    std::unique_lock lock(m_);
    ++held_;
    cv_.wait(lock, [&] { return open_; });
    --held_;
  }
  // Whether a frame waits at the gate now.
  bool holding() {
    std::lock_guard lock(m_);
    return held_ > 0;
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  bool open_ = true;
  int held_ = 0;
};

// A screen as the render thread sees one: show() waits at the gate (a slow or hung renderer);
// with a flip, the frame is pending until the test completes it (or, overdue, the flip stops
// counting as pending without completing). Records the threads it ran on.
class FakeSink final : public ScreenSink {
 public:
  enum class Flip : std::uint8_t { None, Completes, Overdue };
  FakeSink() : flipFd_(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {}
  ~FakeSink() override { ::close(flipFd_); }

  bool busy() const noexcept override { return pending_.load(); }
  int completionFd() const noexcept override { return flipFd_; }
  bool show(const display::Screen& screen) noexcept override {
    showThread = std::this_thread::get_id();
    gate.pass();
    lastKind = screen.index();
    ++shows;
    if (flip == Flip::None) return true;
    pending_.store(true);
    return false;
  }
  bool onCompletion() noexcept override {
    std::uint64_t n = 0;
    if (::read(flipFd_, &n, sizeof n) != sizeof n) return false;
    pending_.store(false);
    return true;
  }
  std::uint64_t failures() const noexcept override { return 0; }

  void completeFlip() const {
    const std::uint64_t one = 1;
    ASSERT_EQ(::write(flipFd_, &one, sizeof one), static_cast<ssize_t>(sizeof one));
  }
  void flipOverdue() { pending_.store(false); }

  Gate gate;
  std::atomic<Flip> flip{Flip::None};
  std::atomic<std::uint64_t> shows{0};
  std::atomic<std::size_t> lastKind{0};
  std::thread::id showThread;  // written on the render thread, read once it stopped

 private:
  int flipFd_;
  std::atomic<bool> pending_{false};
};

struct Threads {
  std::thread::id opened, closed;
};

class FakeSide final : public RenderSide {
 public:
  FakeSide(FakeSink& sink, Threads& t) : sink_(sink), threads_(t) {
    threads_.opened = std::this_thread::get_id();
  }
  ~FakeSide() override { threads_.closed = std::this_thread::get_id(); }
  ScreenSink& sink() noexcept override { return sink_; }
  void betweenFrames() noexcept override {
    // A frame already handed over comes after this, never before.
    if (sink_.shows.load() == showsAtWake.load()) ++betweenBeforeDraw;
    ++between;
  }
  std::atomic<int> between{0}, betweenBeforeDraw{0};
  std::atomic<std::uint64_t> showsAtWake{0};

 private:
  FakeSink& sink_;
  Threads& threads_;
};

struct Rig {
  FakeSink sink;
  Threads threads;
  FakeSide* side = nullptr;
  std::unique_ptr<ThreadedScreen> screen;

  explicit Rig(Clock& clock) {
    auto s = ThreadedScreen::start(clock, [this](ThreadedScreen&) -> Result<std::unique_ptr<RenderSide>> {
      auto made = std::make_unique<FakeSide>(sink, threads);
      side = made.get();
      return std::unique_ptr<RenderSide>(std::move(made));
    });
    if (s) screen = std::move(*s);
  }
};

// The frame loop on two replays of a person standing still (test::StandingReplays), drawing on
// the rig's render thread, on the steady clock.
struct LoopOnRig {
  SteadyClock clock;
  Rig rig{clock};
  test::StandingReplays replays{clock};
  std::unique_ptr<FrameLoop> loop;

  // The test's own ports (inputs, observer, watchdog) are set in replays.ports before.
  void start(const LoopSettings& settings = {}) {
    ASSERT_TRUE(rig.screen);
    replays.ports.screen = rig.screen.get();
    auto fl = replays.startLoop(settings);
    ASSERT_TRUE(fl) << fl.error().message;
    loop = std::move(*fl);
  }
  void stepFor(std::int64_t us) {
    const std::int64_t until = clock.nowUs() + us;
    while (clock.nowUs() < until) loop->step();
  }
};

// A frame shown at t0 with the rig's gate shut holds the simulated time until the render thread
// answers it (the gate opened a tenth of a second later, really); answered, the time moves on.
void expectTheFrameInFlightHoldsTheTime(Rig& rig, Clock& clock, std::int64_t t0) {
  std::thread opener([&] {
    std::this_thread::sleep_for(100ms);
    rig.sink.gate.open();
  });
  pollfd p{rig.screen->completionFd(), POLLIN, 0};
  const int ready = clock.wait(std::span(&p, 1), t0 + kS);
  opener.join();
  EXPECT_EQ(ready, 1) << "the clock went to its deadline with the frame still drawing";
  EXPECT_EQ(clock.nowUs(), t0) << "the frame in flight did not hold the time";
  EXPECT_TRUE(rig.screen->onCompletion());
  EXPECT_EQ(clock.wait({}, t0 + kS), 0);
  EXPECT_EQ(clock.nowUs(), t0 + kS) << "the answered frame still holds the time";
}

// Waits (really, at most five seconds) for the screen's answer, as the loop's poll would.
bool answered(ThreadedScreen& s, std::chrono::milliseconds within = 5000ms) {
  pollfd p{s.completionFd(), POLLIN, 0};
  return ::poll(&p, 1, static_cast<int>(within.count())) == 1;
}

TEST(ThreadedScreen, TheSideIsOpenedDrawnOnAndClosedOnTheRenderThread) {
  SteadyClock clock;
  Rig rig(clock);
  ASSERT_TRUE(rig.screen);
  const display::Screen screen = display::CountdownScreen{};
  EXPECT_FALSE(rig.screen->show(screen)) << "the answer comes through the completion fd";
  EXPECT_TRUE(rig.screen->busy());
  ASSERT_TRUE(answered(*rig.screen));
  EXPECT_TRUE(rig.screen->onCompletion());
  EXPECT_FALSE(rig.screen->busy());
  EXPECT_EQ(rig.sink.lastKind.load(), screen.index());
  rig.screen->stop();
  const auto me = std::this_thread::get_id();
  EXPECT_NE(rig.threads.opened, me);
  EXPECT_EQ(rig.sink.showThread, rig.threads.opened);
  EXPECT_EQ(rig.threads.closed, rig.threads.opened);
}

TEST(ThreadedScreen, TheOpenersErrorIsReturned) {
  SteadyClock clock;
  auto s = ThreadedScreen::start(clock, [](ThreadedScreen&) -> Result<std::unique_ptr<RenderSide>> {
    return fail(ErrorCode::NotFound, "screen: no connected screen");
  });
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, ErrorCode::NotFound);
  EXPECT_EQ(s.error().message, "screen: no connected screen");
}

TEST(ThreadedScreen, ShowReturnsAtOnceWhileTheRendererIsSlow) {
  SteadyClock clock;
  Rig rig(clock);
  ASSERT_TRUE(rig.screen);
  rig.sink.gate.shut();
  const display::Screen screen = display::SessionScreen{};
  EXPECT_FALSE(rig.screen->show(screen));  // returns with the renderer held at the gate
  EXPECT_TRUE(rig.screen->busy());
  EXPECT_FALSE(answered(*rig.screen, 100ms)) << "answered before the frame was drawn";
  EXPECT_FALSE(rig.screen->onCompletion());  // a spurious wake-up takes nothing
  EXPECT_TRUE(rig.screen->busy());
  rig.sink.gate.open();
  ASSERT_TRUE(answered(*rig.screen));
  EXPECT_TRUE(rig.screen->onCompletion());
  EXPECT_EQ(rig.screen->shownFrames(), 1u);
}

TEST(ThreadedScreen, TheFlipIsWaitedForOnTheRenderThread) {
  SteadyClock clock;
  Rig rig(clock);
  ASSERT_TRUE(rig.screen);
  rig.sink.flip = FakeSink::Flip::Completes;
  const display::Screen screen = display::IdleScreen{};
  rig.screen->show(screen);
  EXPECT_FALSE(answered(*rig.screen, 100ms)) << "answered before the flip completed";
  rig.sink.completeFlip();
  ASSERT_TRUE(answered(*rig.screen));
  EXPECT_TRUE(rig.screen->onCompletion());
}

TEST(ThreadedScreen, AFrameBehindAnOverdueFlipIsAnsweredNotShown) {
  SteadyClock clock;
  Rig rig(clock);
  ASSERT_TRUE(rig.screen);
  rig.sink.flip = FakeSink::Flip::Overdue;
  const display::Screen screen = display::IdleScreen{};
  rig.screen->show(screen);
  EXPECT_FALSE(answered(*rig.screen, 100ms));
  rig.sink.flipOverdue();  // the flip's timeout: no longer pending, never completed
  ASSERT_TRUE(answered(*rig.screen));
  EXPECT_FALSE(rig.screen->onCompletion()) << "a frame that never reached the screen";
  EXPECT_FALSE(rig.screen->busy());
  EXPECT_EQ(rig.screen->answered(), 1u);
  EXPECT_EQ(rig.screen->shownFrames(), 0u);
}

TEST(ThreadedScreen, AWakeUpRunsTheBetweenFramesWorkBeforeTheNextFrame) {
  SteadyClock clock;
  Rig rig(clock);
  ASSERT_TRUE(rig.screen);
  const int before = rig.side->between.load();
  rig.screen->wake();
  for (int i = 0; i < 500 && rig.side->between.load() == before; ++i)
    std::this_thread::sleep_for(10ms);
  EXPECT_GT(rig.side->between.load(), before);
  // A frame handed over: the work waiting (e.g. a read-back of the frame shown) runs first.
  rig.side->showsAtWake = rig.sink.shows.load();
  const int beforeDraw = rig.side->betweenBeforeDraw.load();
  const display::Screen screen = display::IdleScreen{};
  rig.screen->show(screen);
  ASSERT_TRUE(answered(*rig.screen));
  rig.screen->onCompletion();
  EXPECT_GT(rig.side->betweenBeforeDraw.load(), beforeDraw);
}

TEST(ThreadedScreen, HandingOverAndTakingTheAnswerAllocateNothing) {
  if (!test::allocationCountingAvailable())
    GTEST_SKIP() << "allocation counting is off under the sanitizers";
  SteadyClock clock;
  Rig rig(clock);
  ASSERT_TRUE(rig.screen);
  const display::Screen screen = display::SessionScreen{};
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;  // this (the loop's) thread
    for (int i = 0; i < 200; ++i) {
      rig.screen->show(screen);
      if (!answered(*rig.screen)) break;
      rig.screen->onCompletion();
    }
    allocations = counter.count();
  }
  EXPECT_EQ(rig.screen->shownFrames(), 200u);
  EXPECT_EQ(allocations, 0u);
}

// The render thread yields to the loop: nicer, and a batch thread, whose wake-ups (a frame handed
// over) never preempt the loop's step.
TEST(ThreadedScreen, TheRenderThreadIsANicerBatchThread) {
  SteadyClock clock;
  FakeSink sink;
  Threads threads;
  int policy = -1, nice = 0;
  errno = 0;
  const int loopNice = ::getpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()));
  if (loopNice >= 19)
    GTEST_SKIP() << "the tests run at the lowest priority already (nice 19): no thread can be nicer";
  auto s = ThreadedScreen::start(clock, [&](ThreadedScreen&) -> Result<std::unique_ptr<RenderSide>> {
    policy = ::sched_getscheduler(0);
    nice = ::getpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()));
    return std::unique_ptr<RenderSide>(std::make_unique<FakeSide>(sink, threads));
  });
  ASSERT_TRUE(s);
  (*s)->stop();
  EXPECT_EQ(policy, SCHED_BATCH);
  EXPECT_GT(nice, loopNice);
  EXPECT_EQ(::sched_getscheduler(0), SCHED_OTHER) << "the loop's thread changed too";
}

// Under the simulated clock drawing takes no time: the clock waits for the frame in flight.
TEST(ThreadedScreen, AFrameInFlightHoldsTheSimulatedTime) {
  SimulatedClock clock;
  Rig rig(clock);
  ASSERT_TRUE(rig.screen);
  rig.sink.gate.shut();
  const display::Screen screen = display::SessionScreen{};
  const std::int64_t t0 = clock.nowUs();
  rig.screen->show(screen);
  expectTheFrameInFlightHoldsTheTime(rig, clock, t0);
}

// The simulated clock with its producers' lock held by someone else (as by a sensor's thread
// taken off the processor in the middle of sleepUntil() on a loaded machine): every producer call
// waits for the test to let go; holds do not.
class ProducersLockedClock final : public Clock {
 public:
  std::int64_t nowUs() const noexcept override { return inner_.nowUs(); }
  int wait(std::span<pollfd> fds, std::int64_t deadlineUs) noexcept override {
    return inner_.wait(fds, deadlineUs);
  }
  int registerProducer() noexcept override {
    std::lock_guard lock(producers);
    return inner_.registerProducer();
  }
  void unregisterProducer(int token) noexcept override {
    std::lock_guard lock(producers);
    inner_.unregisterProducer(token);
  }
  bool sleepUntil(int token, std::int64_t us, const std::atomic<bool>& stop) noexcept override {
    std::lock_guard lock(producers);
    return inner_.sleepUntil(token, us, stop);
  }
  void wake() noexcept override { inner_.wake(); }
  void hold() noexcept override { inner_.hold(); }
  void release() noexcept override { inner_.release(); }
  std::mutex producers;

 private:
  SimulatedClock inner_;
};

// Handing a frame over takes no lock the sensors' threads take: a frame is lent and answered
// while the producers' lock is held elsewhere, and the frame in flight still holds the time.
TEST(ThreadedScreen, LendingAFrameWaitsOnNoLockOfTheClocksProducers) {
  ProducersLockedClock clock;
  Rig rig(clock);
  ASSERT_TRUE(rig.screen);
  const display::Screen screen = display::SessionScreen{};
  const std::int64_t t0 = clock.nowUs();
  std::unique_lock locked(clock.producers);
  rig.sink.gate.shut();
  std::atomic<bool> lent{false};
  std::thread loop([&] {
    rig.screen->show(screen);
    lent = true;
  });
  for (int i = 0; i < 500 && !lent; ++i) std::this_thread::sleep_for(10ms);
  const bool lentWhileLocked = lent;
  locked.unlock();  // a show() waiting on it goes on now, so that the thread can be joined
  loop.join();
  EXPECT_TRUE(lentWhileLocked) << "show() waited on the producers' lock";
  expectTheFrameInFlightHoldsTheTime(rig, clock, t0);
}

// Through the frame loop: the renderer hangs in a frame; the loop goes on taking sensor frames and
// the watchdog goes hungry within its window.
TEST(ThreadedScreen, AHungRendererStopsTheWatchdogButNotTheLoop) {
  LoopOnRig l;
  test::CountingWatchdog dog(l.clock);
  l.replays.ports.watchdog = &dog;
  LoopSettings settings;
  ASSERT_NO_FATAL_FAILURE(l.start(settings));

  l.stepFor(kS / 2);
  ASSERT_GT(l.loop->counters().shown, 0u);
  ASSERT_GT(dog.feeds, 0u);

  l.rig.sink.gate.shut();  // the next frame never finishes drawing
  const std::int64_t hungUs = l.clock.nowUs();
  const std::uint64_t fused = l.loop->counters().fused;
  l.stepFor(2 * kS);
  l.loop->stop();
  EXPECT_LE(dog.lastFeedUs, hungUs + settings.watchdogWindowUs + kS / 4)
      << "the watchdog was fed while the renderer hung";
  EXPECT_GT(l.loop->counters().fused, fused + 40) << "the loop waited on the renderer";
  l.rig.sink.gate.open();  // lets the render thread finish the frame lent, and close
  l.rig.screen->stop();    // before the loop, whose screen that frame is, goes
}


// Tells the states the loop reports with each shown frame.
class ShownStates final : public LoopObserver {
 public:
  ShownStates() { states.reserve(4096); }
  void onShown(std::uint64_t, kiosk::State state) noexcept override {
    if (states.size() < states.capacity()) states.push_back(state);
  }
  std::vector<kiosk::State> states;
};

// A frame filled on the idle screen and still drawing when a press moves the kiosk on is reported
// shown as the idle screen's: what the observer does on a state's first frame (the demo's
// result.png) gets that state's picture, not the one before.
TEST(ThreadedScreen, AShownFrameIsReportedWithTheStateItWasFilledIn) {
  LoopOnRig l;
  demo::ScriptedInput script;
  InputPort* inputs[] = {&script};
  ShownStates observer;
  l.replays.ports.inputs = inputs;
  l.replays.ports.observer = &observer;
  ASSERT_NO_FATAL_FAILURE(l.start());
  FrameLoop& fl = *l.loop;
  Rig& rig = l.rig;
  const std::int64_t t0 = l.clock.nowUs();
  l.stepFor(kS / 4);
  ASSERT_EQ(fl.kiosk().state(), kiosk::State::Idle);
  ASSERT_FALSE(observer.states.empty());

  rig.sink.gate.shut();  // the next frame lent stays in the drawing
  while (!rig.sink.gate.holding() && l.clock.nowUs() < t0 + 2 * kS) fl.step();
  ASSERT_TRUE(rig.sink.gate.holding());
  ASSERT_EQ(fl.kiosk().state(), kiosk::State::Idle) << "the frame in the drawing is idle's";
  script.add(l.clock.nowUs(), kiosk::Button::Start);
  while (fl.kiosk().state() == kiosk::State::Idle && l.clock.nowUs() < t0 + 4 * kS) fl.step();
  ASSERT_NE(fl.kiosk().state(), kiosk::State::Idle) << "the press moved the kiosk on";
  const std::size_t before = observer.states.size();
  rig.sink.gate.open();
  while (observer.states.size() == before && l.clock.nowUs() < t0 + 6 * kS) fl.step();
  fl.stop();
  rig.screen->stop();
  ASSERT_GT(observer.states.size(), before);
  EXPECT_EQ(observer.states[before], kiosk::State::Idle) << "the frame shown was the idle screen";
}

}  // namespace
}  // namespace tandem::loop
