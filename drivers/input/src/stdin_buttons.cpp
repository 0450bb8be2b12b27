// Development keys on standard input: s, c, n short; S, C, N long; anything else ignored.

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>

#include "input/button_inputs.hpp"

namespace tandem::input {
namespace {

class StdinButtons final : public ButtonInput {
 public:
  StdinButtons(int fd, ButtonTiming timing) : fd_(fd), timing_(timing) {
    const int flags = ::fcntl(fd_, F_GETFL);
    if (flags >= 0) (void)::fcntl(fd_, F_SETFL, flags | O_NONBLOCK);
  }
  int pollFd() const noexcept override { return fd_; }
  bool healthy() const noexcept override { return open_; }

  std::size_t readEdges(std::span<ButtonEdge> out) noexcept override {
    std::size_t n = 0;
    char buf[32];
    while (n + 2 <= out.size()) {
      const std::size_t room = std::min(sizeof buf, (out.size() - n) / 2);
      const ssize_t got = ::read(fd_, buf, room);
      if (got == 0) open_ = false;  // end of input
      if (got <= 0) break;
      const std::int64_t now = monotonicNowUs();
      for (ssize_t i = 0; i < got; ++i) {
        Button b;
        switch (buf[i] | 0x20) {
          case 's':
            b = Button::Start;
            break;
          case 'c':
            b = Button::Calibrate;
            break;
          case 'n':
            b = Button::Next;
            break;
          default:
            continue;
        }
        const bool isLong = buf[i] >= 'A' && buf[i] <= 'Z';
        // Held from now (or after the previous key's press has settled) just past the debounce
        // (short) or the long-press time (long): keys typed together are pressed one by one.
        const std::int64_t held = (isLong ? timing_.longPressUs : timing_.debounceUs) + 1000;
        const std::int64_t from = std::max(now, lastRelease_ + timing_.debounceUs + 1000);
        out[n++] = ButtonEdge{b, true, from};
        out[n++] = ButtonEdge{b, false, from + held};
        lastRelease_ = from + held;
      }
    }
    return n;
  }

 private:
  int fd_;
  ButtonTiming timing_;
  bool open_ = true;
  std::int64_t lastRelease_ = 0;
};

}  // namespace

std::unique_ptr<ButtonInput> stdinButtons(int fd, ButtonTiming timing) {
  return std::make_unique<StdinButtons>(fd, timing);
}

}  // namespace tandem::input
