#include "service/watchdog.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <systemd/sd-daemon.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace tandem::service {

Watchdog::Watchdog() noexcept {
  const char* path = std::getenv("NOTIFY_SOCKET");
  notifying_ = path != nullptr && path[0] != '\0';
  if (!notifying_) return;
  std::uint64_t usec = 0;
  // > 0 only when WATCHDOG_USEC is set and WATCHDOG_PID, if set, is this process.
  if (sd_watchdog_enabled(0, &usec) > 0) intervalUs_ = static_cast<std::int64_t>(usec);
  // The socket for the loop's messages: a path, or an abstract name written with a leading '@'.
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::size_t len = std::strlen(path);
  if ((path[0] != '/' && path[0] != '@') || len >= sizeof addr.sun_path) return;
  std::memcpy(addr.sun_path, path, len);
  if (path[0] == '@') addr.sun_path[0] = '\0';
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (fd < 0) return;
  const auto addrLen = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + len);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), addrLen) != 0) {
    ::close(fd);
    return;
  }
  socket_ = fd;
}

Watchdog::~Watchdog() {
  if (socket_ >= 0) ::close(socket_);
}

bool Watchdog::sendNow(const char* message, std::size_t length) noexcept {
  if (socket_ < 0) return false;
  return ::send(socket_, message, length, MSG_DONTWAIT | MSG_NOSIGNAL) ==
         static_cast<ssize_t>(length);
}

void Watchdog::ready() noexcept {
  if (notifying_) (void)sd_notify(0, "READY=1");
}

void Watchdog::feed(std::int64_t nowUs) noexcept {
  if (!notifying_ || intervalUs_ <= 0) return;
  // A quarter of the interval: three keep-alives may be lost before systemd acts.
  if (fedOnce_ && nowUs - lastFedUs_ < intervalUs_ / 4) return;
  fedOnce_ = true;
  lastFedUs_ = nowUs;
  static constexpr char kMessage[] = "WATCHDOG=1";
  if (sendNow(kMessage, sizeof kMessage - 1)) {
    ++sent_;
  } else {
    ++failed_;
  }
}

void Watchdog::status(std::string_view text) noexcept {
  if (!notifying_) return;
  char buf[224];
  const int len = static_cast<int>(std::min<std::size_t>(text.size(), 200));
  const int n = std::snprintf(buf, sizeof buf, "STATUS=%.*s", len, text.data());
  if (n > 0) (void)sendNow(buf, static_cast<std::size_t>(n));
}

void Watchdog::stopping() noexcept {
  if (notifying_) (void)sd_notify(0, "STOPPING=1");
}

}  // namespace tandem::service
