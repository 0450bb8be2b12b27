#include "loop/threaded_screen.hpp"

#include <poll.h>
#include <sched.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace tandem::loop {
namespace {

// While a presented frame waits for its flip the render thread looks at the sink again this
// often: a KMS flip overdue by its timeout (250 ms) no longer keeps the sink busy.
constexpr int kFlipRecheckMs = 16;

// Drawing yields the processor to the loop: the render thread, and the rasteriser threads Mesa's
// llvmpipe starts from it (they inherit both), run this much nicer than the loop, and as batch
// threads (SCHED_BATCH: a woken batch thread never preempts the one running, sched(7)), so that
// handing the renderer a frame or its rasterising does not put the loop's step off the processor.
// Nice 5 weighs a third of nice 0 (the kernel's nice-to-weight table): drawing still gets the
// processor time the loop leaves.
constexpr int kRenderNiceness = 5;

void yieldToTheLoop() noexcept {
  const sched_param none{};
  (void)::sched_setscheduler(0, SCHED_BATCH, &none);  // 0: this thread; keeps its nice value
  const auto self = static_cast<id_t>(::gettid());
  errno = 0;
  const int now = ::getpriority(PRIO_PROCESS, self);
  if (errno == 0) ::setpriority(PRIO_PROCESS, self, now + kRenderNiceness);
}

void signal(int fd) noexcept {
  const std::uint64_t one = 1;
  [[maybe_unused]] const auto n = ::write(fd, &one, sizeof one);
}

// True when the eventfd had been written since it was last drained.
bool drain(int fd) noexcept {
  std::uint64_t count = 0;
  return ::read(fd, &count, sizeof count) == static_cast<ssize_t>(sizeof count) && count > 0;
}

}  // namespace

Result<std::unique_ptr<ThreadedScreen>> ThreadedScreen::start(Clock& clock, Opener open) {
  std::unique_ptr<ThreadedScreen> t(new ThreadedScreen(clock));
  t->wakeFd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  t->doneFd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (t->wakeFd_ < 0 || t->doneFd_ < 0)
    return fail(ErrorCode::Io, std::string("screen: eventfd: ") + std::strerror(errno));
  t->thread_ = std::thread([self = t.get(), open = std::move(open)] { self->run(open); });
  t->opened_.wait(0, std::memory_order_acquire);
  if (t->opened_.load(std::memory_order_acquire) < 0) {
    t->thread_.join();
    return std::unexpected(t->openError_);
  }
  return t;
}

ThreadedScreen::~ThreadedScreen() {
  stop();
  if (wakeFd_ >= 0) ::close(wakeFd_);
  if (doneFd_ >= 0) ::close(doneFd_);
}

void ThreadedScreen::stop() noexcept {
  if (!thread_.joinable()) return;
  quit_.store(true, std::memory_order_release);
  wake();
  thread_.join();
  if (lent_.exchange(nullptr, std::memory_order_acq_rel) != nullptr)
    clock_.release();  // a frame lent and never taken
}

void ThreadedScreen::wake() noexcept {
  signal(wakeFd_);
}

bool ThreadedScreen::show(const display::Screen& screen) noexcept {
  if (inFlight_) return false;  // the contract is to wait while busy(): nothing to lend
  if (!running_.load(std::memory_order_acquire)) {
    ++refused_;
    return false;
  }
  inFlight_ = true;
  clock_.hold();  // lock-free: released by the render thread once it has answered
  lent_.store(&screen, std::memory_order_release);
  signal(wakeFd_);
  return false;
}

bool ThreadedScreen::onCompletion() noexcept {
  if (!drain(doneFd_)) return false;
  inFlight_ = false;
  return lastShown_.load(std::memory_order_acquire);
}

std::uint64_t ThreadedScreen::failures() const noexcept {
  return refused_ + drawFailures_.load(std::memory_order_relaxed);
}

void ThreadedScreen::run(const Opener& open) noexcept {
  yieldToTheLoop();  // before open(): the rasteriser threads start there
  {
    auto side = open(*this);
    if (!side) {
      openError_ = side.error();
      opened_.store(-1, std::memory_order_release);
      opened_.notify_all();
      return;
    }
    side_ = std::move(*side);
  }
  running_.store(true, std::memory_order_release);
  opened_.store(1, std::memory_order_release);
  opened_.notify_all();

  ScreenSink& sink = side_->sink();
  bool woken = false;  // a wake-up taken while waiting for a flip, not yet acted on
  while (!quit_.load(std::memory_order_acquire)) {
    if (!woken) {
      pollfd p{wakeFd_, POLLIN, 0};
      if (::poll(&p, 1, -1) < 0 && errno != EINTR) break;
    }
    drain(wakeFd_);
    woken = false;
    // Taken first: what the loop asked for before it lent this frame (a read-back of the frame
    // shown) is then visible to betweenFrames(), which runs before the frame is drawn.
    const display::Screen* screen = lent_.exchange(nullptr, std::memory_order_acq_rel);
    side_->betweenFrames();
    if (screen == nullptr) continue;
    const bool shown = draw(sink, *screen, woken);
    drawFailures_.store(sink.failures(), std::memory_order_relaxed);
    answered_.fetch_add(1, std::memory_order_relaxed);
    if (shown) shown_.fetch_add(1, std::memory_order_relaxed);
    lastShown_.store(shown, std::memory_order_release);
    signal(doneFd_);
    // The time moves on once the answer is there for the loop to take (the simulated clock polls
    // the loop's descriptors before it moves the time).
    clock_.release();
  }
  running_.store(false, std::memory_order_release);
  side_->betweenFrames();
  side_.reset();  // the display and its GL context end on the thread they were made on
}

// Draws and presents one frame, then waits for its flip where the sink has one pending: true
// when the frame reached the screen.
bool ThreadedScreen::draw(ScreenSink& sink, const display::Screen& screen, bool& woken) noexcept {
  bool shown = sink.show(screen);
  while (!shown && sink.busy() && !quit_.load(std::memory_order_acquire)) {
    pollfd p[2] = {{sink.completionFd(), POLLIN, 0}, {wakeFd_, POLLIN, 0}};
    if (::poll(p, 2, kFlipRecheckMs) < 0 && errno != EINTR) break;
    if (p[1].revents & POLLIN) {
      drain(wakeFd_);
      woken = true;
    }
    if (p[0].revents & (POLLIN | POLLERR | POLLHUP)) shown = sink.onCompletion();
  }
  return shown;
}

}  // namespace tandem::loop
