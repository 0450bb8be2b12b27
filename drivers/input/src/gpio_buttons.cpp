// GPIO buttons through libgpiod 1.6: one line request with both-edge events per button, their
// event descriptors gathered in one epoll descriptor for the loop's poll().

#include <gpiod.h>
#include <poll.h>
#include <sys/epoll.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "input/button_inputs.hpp"

namespace tandem::input {
namespace {

std::string chipsPresent() {
  std::string list;
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator("/dev", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.starts_with("gpiochip")) list += (list.empty() ? "" : ", ") + name;
  }
  return list.empty() ? "no GPIO chip exists here (/dev/gpiochip*)" : "present: " + list;
}

class GpioButtons final : public ButtonInput {
 public:
  GpioButtons(gpiod_chip* chip, int epollFd) : chip_(chip), epoll_(epollFd) {}
  ~GpioButtons() override {
    for (auto& l : lines_) gpiod_line_release(l.line);
    if (epoll_ >= 0) ::close(epoll_);
    gpiod_chip_close(chip_);
  }
  GpioButtons(const GpioButtons&) = delete;
  GpioButtons& operator=(const GpioButtons&) = delete;

  struct Line {
    gpiod_line* line;
    int fd;
    Button button;
  };

  Result<void> add(const GpioLine& l, bool activeLow, const std::string& consumer) {
    gpiod_line* line = gpiod_chip_get_line(chip_, l.offset);
    if (line == nullptr) {
      return fail(ErrorCode::NotFound, "GPIO line " + std::to_string(l.offset) + " of " +
                                           gpiod_chip_name(chip_) + " does not exist (it has " +
                                           std::to_string(gpiod_chip_num_lines(chip_)) + " lines)");
    }
    // Edges are taken physically and inverted here for active-low buttons; the pull resistor
    // holds the released level (a chip without bias support gets the request without it).
    gpiod_line_request_config cfg{};
    cfg.consumer = consumer.c_str();
    cfg.request_type = GPIOD_LINE_REQUEST_EVENT_BOTH_EDGES;
    cfg.flags =
        activeLow ? GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_UP : GPIOD_LINE_REQUEST_FLAG_BIAS_PULL_DOWN;
    if (gpiod_line_request(line, &cfg, 0) != 0) {
      cfg.flags = 0;
      if (gpiod_line_request(line, &cfg, 0) != 0) {
        const int e = errno;
        return fail(e == EBUSY                  ? ErrorCode::Busy
                    : e == EACCES || e == EPERM ? ErrorCode::Permission
                                                : ErrorCode::Io,
                    "GPIO line " + std::to_string(l.offset) + " of " + gpiod_chip_name(chip_) +
                        ": " + std::strerror(e) +
                        (e == EBUSY ? " (another program holds it)" : ""));
      }
    }
    const int fd = gpiod_line_event_get_fd(line);
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.u32 = static_cast<std::uint32_t>(lines_.size());
    if (fd < 0 || ::epoll_ctl(epoll_, EPOLL_CTL_ADD, fd, &ev) != 0) {
      gpiod_line_release(line);
      return fail(ErrorCode::Io, std::string("GPIO events: ") + std::strerror(errno));
    }
    lines_.push_back({line, fd, l.button});
    activeLow_ = activeLow;
    return {};
  }

  int pollFd() const noexcept override { return epoll_; }

  std::size_t readEdges(std::span<ButtonEdge> out) noexcept override {
    std::size_t n = 0;
    for (const Line& l : lines_) {
      pollfd p{l.fd, POLLIN, 0};
      while (n < out.size() && ::poll(&p, 1, 0) == 1 && (p.revents & POLLIN)) {
        gpiod_line_event events[8];
        const unsigned want = static_cast<unsigned>(std::min<std::size_t>(8, out.size() - n));
        const int got = gpiod_line_event_read_fd_multiple(l.fd, events, want);
        if (got <= 0) break;
        for (int i = 0; i < got; ++i) {
          const bool rising = events[i].event_type == GPIOD_LINE_EVENT_RISING_EDGE;
          // Kernels from 5.7 stamp line events with CLOCK_MONOTONIC.
          out[n++] = ButtonEdge{l.button, rising != activeLow_,
                                static_cast<std::int64_t>(events[i].ts.tv_sec) * 1'000'000 +
                                    events[i].ts.tv_nsec / 1000};
        }
      }
    }
    return n;
  }

 private:
  gpiod_chip* chip_;
  int epoll_;
  bool activeLow_ = true;
  std::vector<Line> lines_;
};

}  // namespace

Result<std::unique_ptr<ButtonInput>> openGpioButtons(const GpioOptions& o) {
  if (o.lines.empty()) return fail(ErrorCode::InvalidArgument, "no GPIO button lines configured");
  gpiod_chip* chip = gpiod_chip_open_lookup(o.chip.c_str());
  if (chip == nullptr) {
    const int e = errno;
    if (e == EACCES || e == EPERM) {
      return fail(ErrorCode::Permission, "GPIO chip '" + o.chip + "': " + std::strerror(e) +
                                             " (the tandem user needs the gpio group)");
    }
    return fail(ErrorCode::NotFound, "GPIO chip '" + o.chip + "' not found; " + chipsPresent());
  }
  const int ep = ::epoll_create1(EPOLL_CLOEXEC);
  if (ep < 0) {
    gpiod_chip_close(chip);
    return fail(ErrorCode::Io, std::string("epoll: ") + std::strerror(errno));
  }
  auto buttons = std::make_unique<GpioButtons>(chip, ep);
  for (const GpioLine& l : o.lines) {
    if (auto ok = buttons->add(l, o.activeLow, o.consumer); !ok) return std::unexpected(ok.error());
  }
  return std::unique_ptr<ButtonInput>(std::move(buttons));
}

}  // namespace tandem::input
