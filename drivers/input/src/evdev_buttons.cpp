// Keys through evdev (linux/input.h): EV_KEY press (1) and release (0); autorepeat (2) ignored.

#include <fcntl.h>
#include <linux/input.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "input/button_inputs.hpp"

namespace tandem::input {
namespace {

class EvdevButtons final : public ButtonInput {
 public:
  EvdevButtons(int fd, std::vector<KeyBinding> keys) : fd_(fd), keys_(std::move(keys)) {}
  ~EvdevButtons() override {
    if (fd_ >= 0) ::close(fd_);
  }
  EvdevButtons(const EvdevButtons&) = delete;
  EvdevButtons& operator=(const EvdevButtons&) = delete;

  int pollFd() const noexcept override { return fd_; }
  bool healthy() const noexcept override { return healthy_; }

  std::size_t readEdges(std::span<ButtonEdge> out) noexcept override {
    std::size_t n = 0;
    input_event ev[16];
    while (n < out.size()) {
      const ssize_t got = ::read(fd_, ev, sizeof ev);
      if (got < 0) {
        if (errno == ENODEV) healthy_ = false;  // unplugged
        break;
      }
      if (got == 0) break;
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
  int fd_;
  std::vector<KeyBinding> keys_;
  bool healthy_ = true;
  input_event partial_{};
  std::size_t partialBytes_ = 0;
};

}  // namespace

std::unique_ptr<ButtonInput> evdevButtonsOnFd(int fd, std::vector<KeyBinding> keys) {
  return std::make_unique<EvdevButtons>(fd, std::move(keys));
}

Result<std::unique_ptr<ButtonInput>> openEvdevButtons(const EvdevOptions& o) {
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
  return evdevButtonsOnFd(fd, o.keys);
}

}  // namespace tandem::input
