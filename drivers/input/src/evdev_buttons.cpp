// Keys through evdev (linux/input.h): EV_KEY press (1) and release (0); autorepeat (2) ignored.
// An unplugged device (read: ENODEV; poll: POLLHUP/POLLERR; a pipe: end of file) is closed and
// leaves the loop's poll set (pollFd() -1, healthy() false); a thread of its own tries to open it
// again every second and hands the new descriptor to the loop, which takes it in readEdges().

#include <fcntl.h>
#include <linux/input.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <mutex>
#include <thread>

#include "input/button_inputs.hpp"

namespace tandem::input {
namespace {

class EvdevButtons final : public ButtonInput {
 public:
  EvdevButtons(int fd, std::vector<KeyBinding> keys, EvdevReopen reopen,
               std::chrono::milliseconds retry)
      : fd_(fd), keys_(std::move(keys)), reopen_(std::move(reopen)), retry_(retry) {
    if (reopen_) reopener_ = std::thread([this] { reopenWhenLost(); });
  }
  ~EvdevButtons() override {
    if (reopener_.joinable()) {
      {
        std::lock_guard lock(mutex_);
        quit_ = true;
      }
      cv_.notify_all();
      reopener_.join();
    }
    if (fd_ >= 0) ::close(fd_);
    const int waiting = reopened_.exchange(-1);
    if (waiting >= 0) ::close(waiting);
  }
  EvdevButtons(const EvdevButtons&) = delete;
  EvdevButtons& operator=(const EvdevButtons&) = delete;

  int pollFd() const noexcept override { return fd_; }
  bool healthy() const noexcept override { return fd_ >= 0; }

  std::size_t readEdges(std::span<ButtonEdge> out) noexcept override {
    if (fd_ < 0) adoptReopened();
    std::size_t n = 0;
    input_event ev[16];
    while (n < out.size() && fd_ >= 0) {
      const ssize_t got = ::read(fd_, ev, sizeof ev);
      if (got < 0) {
        if (errno == ENODEV || errno == EIO) lost();  // unplugged
        break;
      }
      if (got == 0) {  // end of file: the writer went away (a pipe), or the device did
        lost();
        break;
      }
      // evdev hands out whole events; a pipe in a test could split one: keep the remainder.
      std::size_t bytes = static_cast<std::size_t>(got);
      const auto* p = reinterpret_cast<const unsigned char*>(ev);
      while (bytes > 0) {
        const std::size_t take = std::min(bytes, sizeof(input_event) - partialBytes_);
        std::memcpy(reinterpret_cast<unsigned char*>(&partial_) + partialBytes_, p, take);
        partialBytes_ += take;
        p += take;
        bytes -= take;
        if (partialBytes_ < sizeof(input_event)) break;
        partialBytes_ = 0;
        if (partial_.type != EV_KEY || partial_.value == 2 || n == out.size()) continue;
        for (const KeyBinding& k : keys_) {
          if (k.code == partial_.code) {
            out[n++] = ButtonEdge{k.button, partial_.value != 0,
                                  static_cast<std::int64_t>(partial_.input_event_sec) * 1'000'000 +
                                      static_cast<std::int64_t>(partial_.input_event_usec)};
          }
        }
      }
    }
    return n;
  }

 private:
  // On the loop: the descriptor is closed and leaves the poll set; the reopener is woken.
  void lost() noexcept {
    ::close(fd_);
    fd_ = -1;
    partialBytes_ = 0;
    if (!reopen_) return;
    {
      std::lock_guard lock(mutex_);
      wanted_ = true;
    }
    cv_.notify_all();
  }
  void adoptReopened() noexcept {
    const int fd = reopened_.exchange(-1);
    if (fd >= 0) fd_ = fd;
  }
  // The reopener's thread: sleeps until the device is lost, then tries every retry_.
  void reopenWhenLost() {
    std::unique_lock lock(mutex_);
    for (;;) {
      cv_.wait(lock, [&] { return quit_ || wanted_; });
      if (quit_) return;
      lock.unlock();
      const int fd = reopen_();
      lock.lock();
      if (fd >= 0) {
        wanted_ = false;
        reopened_.store(fd);
        continue;
      }
      cv_.wait_for(lock, retry_, [&] { return quit_; });
    }
  }

  int fd_;  // -1 while the device is gone
  std::vector<KeyBinding> keys_;
  input_event partial_{};
  std::size_t partialBytes_ = 0;
  EvdevReopen reopen_;
  std::chrono::milliseconds retry_;
  std::atomic<int> reopened_{-1};  // opened again, for the loop to take
  std::mutex mutex_;
  std::condition_variable cv_;
  bool wanted_ = false, quit_ = false;  // under mutex_
  std::thread reopener_;
};

// Opens the device as the kiosk reads it: non-blocking, event times on CLOCK_MONOTONIC, grabbed.
Result<int> openEvdevDevice(const EvdevOptions& o) {
  const int fd = ::open(o.device.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    const int e = errno;
    return fail(e == ENOENT   ? ErrorCode::NotFound
                : e == EACCES ? ErrorCode::Permission
                              : ErrorCode::Io,
                "input device " + o.device + ": " + std::strerror(e) +
                    (e == EACCES ? " (the tandem user needs the input group)" : ""));
  }
  int version = 0;
  if (::ioctl(fd, EVIOCGVERSION, &version) != 0) {
    ::close(fd);
    return fail(ErrorCode::BadInput, o.device + " is not an evdev input device");
  }
  // Event times on the loop's clock.
  int clock = CLOCK_MONOTONIC;
  if (::ioctl(fd, EVIOCSCLOCKID, &clock) != 0) {
    const int e = errno;
    ::close(fd);
    return fail(ErrorCode::Io,
                o.device + ": cannot switch to the monotonic clock: " + std::strerror(e));
  }
  if (o.grab) (void)::ioctl(fd, EVIOCGRAB, 1);  // best effort: a console still works without it
  return fd;
}

}  // namespace

std::unique_ptr<ButtonInput> evdevButtonsOnFd(int fd, std::vector<KeyBinding> keys,
                                              EvdevReopen reopen,
                                              std::chrono::milliseconds retry) {
  return std::make_unique<EvdevButtons>(fd, std::move(keys), std::move(reopen), retry);
}

Result<std::unique_ptr<ButtonInput>> openEvdevButtons(const EvdevOptions& o) {
  auto fd = openEvdevDevice(o);
  if (!fd) return std::unexpected(fd.error());
  EvdevReopen again = [o] {
    auto r = openEvdevDevice(o);
    return r ? *r : -1;
  };
  return evdevButtonsOnFd(*fd, o.keys, std::move(again));
}

}  // namespace tandem::input
