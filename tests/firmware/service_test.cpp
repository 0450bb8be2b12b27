// The service wrappers: sd_notify readiness and watchdog keep-alives on a socket that stands in
// for systemd's, and the loop's log queue (no allocation on the write side, drops counted).

#include <gtest/gtest.h>

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "run_command.hpp"
#include "service/log_queue.hpp"
#include "service/watchdog.hpp"

namespace tandem::service {
namespace {

// A datagram socket in place of systemd's notification socket, with the environment systemd
// gives a Type=notify service with WatchdogSec.
class FakeServiceManager {
 public:
  explicit FakeServiceManager(std::int64_t watchdogUs) {
    path_ = (test::scratchDir("notify") / "notify.sock").string();
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof addr.sun_path, "%s", path_.c_str());
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << path_;
    ::setenv("NOTIFY_SOCKET", path_.c_str(), 1);
    if (watchdogUs > 0) {
      ::setenv("WATCHDOG_USEC", std::to_string(watchdogUs).c_str(), 1);
      ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
    }
  }
  ~FakeServiceManager() {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
    ::unsetenv("WATCHDOG_PID");
    ::close(fd_);
  }
  std::vector<std::string> received() {
    std::vector<std::string> out;
    char buf[512];
    pollfd p{fd_, POLLIN, 0};
    while (::poll(&p, 1, 0) == 1) {
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      out.emplace_back(buf, static_cast<std::size_t>(n));
    }
    return out;
  }

 private:
  std::string path_;
  int fd_ = -1;
};

TEST(Watchdog, OutsideSystemdEveryCallIsANoOp) {
  ::unsetenv("NOTIFY_SOCKET");
  Watchdog w;
  EXPECT_FALSE(w.notifying());
  EXPECT_FALSE(w.watchdogEnabled());
  w.ready();
  w.feed(0);
  EXPECT_EQ(w.sent(), 0u);
}

TEST(Watchdog, ReadyStatusAndStopping) {
  FakeServiceManager systemd(0);
  Watchdog w;
  EXPECT_TRUE(w.notifying());
  EXPECT_FALSE(w.watchdogEnabled());
  w.ready();
  w.status("idle: 6 routines, 2 sensors");
  w.stopping();
  const auto got = systemd.received();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0], "READY=1");
  EXPECT_EQ(got[1], "STATUS=idle: 6 routines, 2 sensors");
  EXPECT_EQ(got[2], "STOPPING=1");
}

TEST(Watchdog, FedFramesSendAQuarterIntervalApartAndAStalledLoopSendsNothing) {
  FakeServiceManager systemd(400'000);
  Watchdog w;
  ASSERT_TRUE(w.watchdogEnabled());
  EXPECT_EQ(w.intervalUs(), 400'000);
  // One second of frames at 30 Hz: a keep-alive at once, then on the first frame at least
  // 100 ms (a quarter of the interval) later: every fourth frame, 133 ms apart.
  std::int64_t t = 0;
  for (; t < 1'000'000; t += 33'333) w.feed(t);
  auto got = systemd.received();
  EXPECT_EQ(got.size(), 8u);
  for (const auto& m : got) EXPECT_EQ(m, "WATCHDOG=1");
  // The loop stalls: no frame, no feed, nothing reaches systemd, which then restarts the service.
  EXPECT_TRUE(systemd.received().empty());
  // Frames flow again.
  w.feed(t + 2'000'000);
  EXPECT_EQ(systemd.received().size(), 1u);
}

TEST(Watchdog, AnotherProcesssWatchdogIsNotOurs) {
  FakeServiceManager systemd(400'000);
  ::setenv("WATCHDOG_PID", "1", 1);
  Watchdog w;
  EXPECT_FALSE(w.watchdogEnabled());
}

TEST(Watchdog, FeedingAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  FakeServiceManager systemd(100'000);
  Watchdog w;
  std::size_t allocations = 0;
  for (std::int64_t t = 0; t < 3'000'000; t += 33'333) {
    test::AllocationCounter count;
    w.feed(t);
    w.status("session: step 2 of 3");
    allocations += count.count();
  }
  // A quarter interval (25 ms) is under a frame period: each of the 91 frames sends.
  EXPECT_EQ(w.sent() + w.failed(), 91u);
  EXPECT_EQ(allocations, 0u);
}

TEST(Watchdog, AFullManagerQueueNeverBlocksTheLoop) {
  FakeServiceManager systemd(100'000);  // nobody reads its socket
  Watchdog w;
  for (std::int64_t t = 0; t < 100'000'000; t += 33'333) w.feed(t);  // ~3000 keep-alives due
  EXPECT_GT(w.failed(), 0u);  // the queue filled; the sends were refused at once
  EXPECT_GT(w.sent(), 0u);
}

TEST(LogQueue, RecordsAreFormattedOnTheOtherSide) {
  LogQueue q(8);
  EXPECT_TRUE(q.log(LogLevel::Warning, "sensor {} lost {} frames ({} ms)", "A00366A0", 12, 2.5));
  EXPECT_TRUE(q.log(LogLevel::Info, "no arguments"));
  EXPECT_TRUE(q.log(LogLevel::Notice, "extra", 7u, true));
  LogRecord r;
  ASSERT_TRUE(q.pop(r));
  EXPECT_EQ(r.level, LogLevel::Warning);
  EXPECT_EQ(formatRecord(r), "sensor A00366A0 lost 12 frames (2.5 ms)");
  ASSERT_TRUE(q.pop(r));
  EXPECT_EQ(formatRecord(r), "no arguments");
  ASSERT_TRUE(q.pop(r));
  EXPECT_EQ(formatRecord(r), "extra 7 true");
  EXPECT_FALSE(q.pop(r));
}

TEST(LogQueue, LongTextIsCutNotOverrun) {
  LogQueue q(2);
  const std::string longText(200, 'x');
  ASSERT_TRUE(q.log(LogLevel::Error, "{}", longText));
  LogRecord r;
  ASSERT_TRUE(q.pop(r));
  EXPECT_EQ(formatRecord(r), std::string(47, 'x'));
}

TEST(LogQueue, AFullRingDropsAndCountsWithoutWaiting) {
  LogQueue q(4);
  for (int k = 0; k < 10; ++k) q.log(LogLevel::Info, "record {}", k);
  EXPECT_EQ(q.dropped(), 6u);
  LogRecord r;
  std::vector<std::string> got;
  while (q.pop(r)) got.push_back(formatRecord(r));
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got.front(), "record 0");
}

TEST(LogQueue, WritingAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  LogQueue q(1024);
  const std::string serial = "A00366A08819045A";
  std::size_t allocations = 0;
  {
    test::AllocationCounter count;
    for (int k = 0; k < 2000; ++k) {  // past the capacity: dropping allocates nothing either
      q.log(LogLevel::Warning, "sensor {} frame {} took {} us", serial, k, 812.5);
    }
    allocations = count.count();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(q.dropped(), 2000u - 1024u);
}

TEST(LogDrain, DrainsEveryRecordOnItsOwnThread) {
  LogQueue q(64);
  {
    LogDrain drain(q, LogSink::Stderr);
    for (int k = 0; k < 20; ++k) q.log(LogLevel::Debug, "drain test {}", k);
    // The destructor drains what is left.
  }
  LogRecord r;
  EXPECT_FALSE(q.pop(r));
}

}  // namespace
}  // namespace tandem::service
