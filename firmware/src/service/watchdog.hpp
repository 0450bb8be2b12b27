#pragma once
// The service manager's side of the kiosk (SPEC §10, §12): Type=notify readiness, the watchdog
// fed by the frame loop while frames flow, a status line for `systemctl status`, and stopping.
// A thin wrapper over libsystemd (sd_watchdog_enabled, sd_notify for READY and STOPPING);
// outside systemd (no NOTIFY_SOCKET) every call does nothing, so the same loop runs from a
// terminal. sd_notify opens a socket per call and may block when the manager's queue is full, so
// the two messages the loop sends (WATCHDOG, STATUS) go through one socket connected at start and
// are sent without waiting: a keep-alive that cannot be sent is counted, never waited for.
// \context Constructed at start (reads the environment). feed() and status() from the frame
// loop: no allocation, no blocking; feed() sends at most every interval/4 (a WatchdogSec=10s
// service sends about every 2.5 s), however often it is called.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace tandem::service {

class Watchdog {
 public:
  // From the environment systemd gives the service (NOTIFY_SOCKET, WATCHDOG_USEC, WATCHDOG_PID).
  Watchdog() noexcept;
  ~Watchdog();
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  bool notifying() const noexcept { return notifying_; }  // NOTIFY_SOCKET is set
  bool watchdogEnabled() const noexcept { return intervalUs_ > 0; }
  std::int64_t intervalUs() const noexcept { return intervalUs_; }  // WatchdogSec, 0 when off

  void ready() noexcept;                        // READY=1, once the loop runs
  void feed(std::int64_t nowUs) noexcept;       // WATCHDOG=1 when due; call once per good frame
  void status(std::string_view text) noexcept;  // STATUS=..., cut at 200 bytes
  void stopping() noexcept;                     // STOPPING=1
  std::uint64_t sent() const noexcept { return sent_; }      // keep-alives sent
  std::uint64_t failed() const noexcept { return failed_; }  // keep-alives the socket refused

 private:
  bool sendNow(const char* message, std::size_t length) noexcept;

  bool notifying_ = false;
  int socket_ = -1;
  std::int64_t intervalUs_ = 0;
  std::int64_t lastFedUs_ = 0;
  bool fedOnce_ = false;
  std::uint64_t sent_ = 0;
  std::uint64_t failed_ = 0;
};

}  // namespace tandem::service
