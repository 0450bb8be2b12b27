#include "service/log_queue.hpp"

#include <systemd/sd-journal.h>

#include <bit>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace tandem::service {

std::string formatRecord(const LogRecord& r) {
  std::string out;
  std::size_t next = 0;
  auto appendArg = [&](const LogArg& a) {
    char buf[64];
    switch (a.kind) {
      case LogArg::Kind::Int:
        std::snprintf(buf, sizeof buf, "%" PRId64, a.v.i);
        break;
      case LogArg::Kind::Unsigned:
        std::snprintf(buf, sizeof buf, "%" PRIu64, a.v.u);
        break;
      case LogArg::Kind::Float:
        std::snprintf(buf, sizeof buf, "%.6g", a.v.d);
        break;
      case LogArg::Kind::Text:
        out += a.text.data();
        return;
      case LogArg::Kind::None:
        return;
    }
    out += buf;
  };
  for (const char* p = r.format; *p != '\0'; ++p) {
    if (p[0] == '{' && p[1] == '}' && next < r.argCount) {
      appendArg(r.args[next++]);
      ++p;
    } else {
      out += *p;
    }
  }
  for (; next < r.argCount; ++next) {
    out += ' ';
    appendArg(r.args[next]);
  }
  return out;
}

LogQueue::LogQueue(std::size_t capacity)
    : ring_(std::make_unique<LogRecord[]>(std::bit_ceil(std::max<std::size_t>(capacity, 2)))),
      mask_(std::bit_ceil(std::max<std::size_t>(capacity, 2)) - 1) {}

LogRecord* LogQueue::claim() noexcept {
  const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
  if (tail - head_.load(std::memory_order_acquire) > mask_) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return nullptr;
  }
  LogRecord* r = &ring_[tail & mask_];
  *r = LogRecord{};
  return r;
}

void LogQueue::publish() noexcept {
  tail_.fetch_add(1, std::memory_order_release);
  wake();  // a futex wake: no allocation, never blocks
}

bool LogQueue::pop(LogRecord& out) noexcept {
  const std::uint64_t head = head_.load(std::memory_order_relaxed);
  if (head == tail_.load(std::memory_order_acquire)) return false;
  out = ring_[head & mask_];
  head_.store(head + 1, std::memory_order_release);
  return true;
}

LogSink defaultLogSink() noexcept {
  return std::getenv("JOURNAL_STREAM") != nullptr ? LogSink::Journal : LogSink::Stderr;
}

LogDrain::LogDrain(LogQueue& queue, LogSink sink) : queue_(queue), sink_(sink) {
  thread_ = std::thread([this] { run(); });
}

LogDrain::~LogDrain() {
  stop_.store(true);
  queue_.wake();
  thread_.join();
}

void LogDrain::run() {
  LogRecord r;
  for (;;) {
    const std::uint64_t seen = queue_.signal().load(std::memory_order_acquire);
    while (queue_.pop(r)) send(r.level, formatRecord(r));
    if (stop_.load()) {
      while (queue_.pop(r)) send(r.level, formatRecord(r));
      return;
    }
    queue_.signal().wait(seen);  // until the loop publishes (or the destructor wakes us)
  }
}

void LogDrain::send(LogLevel level, const std::string& message) {
  static std::mutex stderrLock;
  if (sink_ == LogSink::Journal) {
    sd_journal_send("MESSAGE=%s", message.c_str(), "PRIORITY=%d", static_cast<int>(level),
                    "SYSLOG_IDENTIFIER=tandem", nullptr);
  } else {
    static constexpr const char* kNames[] = {"",        "",       "",     "error",
                                             "warning", "notice", "info", "debug"};
    std::lock_guard lock(stderrLock);
    std::fprintf(stderr, "tandem: %s: %s\n", kNames[static_cast<int>(level) & 7], message.c_str());
  }
  sent_.fetch_add(1);
}

void LogDrain::write(LogLevel level, std::string_view message) {
  send(level, std::string(message));
}

}  // namespace tandem::service
