#pragma once
// Logging from the frame loop without allocating or blocking (DESIGN.md "Threads"; STYLE.md 7):
// the loop writes fixed records (a format that is a string literal, up to four arguments, a time)
// into a single-producer ring sized at start; a drain thread formats them and sends them to the
// journal with their priority (sd_journal_send) or to standard error. A full ring drops the
// record and counts it; the loop never waits.
//
// Formats use "{}" for each argument in order: log(LogLevel::Warning, "sensor {} lost {} frames",
// serial, n). Arguments: integers, floating point, and text (copied, cut at 47 bytes).
// \context log() from one thread only (the loop); the drain runs its own thread. Other threads
// write with LogDrain::write(), which formats and sends at once.

#include <array>
#include <atomic>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>

#include "core/base/clock.hpp"

namespace tandem::service {

enum class LogLevel : std::uint8_t {  // syslog priorities, as the journal takes them
  Error = 3,
  Warning = 4,
  Notice = 5,
  Info = 6,
  Debug = 7,
};

struct LogArg {
  enum class Kind : std::uint8_t { None, Int, Unsigned, Float, Text } kind = Kind::None;
  union {
    std::int64_t i;
    std::uint64_t u;
    double d;
  } v{};
  std::array<char, 48> text{};  // NUL-terminated
};

struct LogRecord {
  std::int64_t timeUs = 0;  // CLOCK_MONOTONIC
  LogLevel level = LogLevel::Info;
  const char* format = "";  // a string literal: it must outlive the record
  std::uint8_t argCount = 0;
  std::array<LogArg, 4> args{};
};

// "{}" replaced by the arguments in order; extra "{}" stay, extra arguments are appended.
std::string formatRecord(const LogRecord& r);

class LogQueue {
 public:
  explicit LogQueue(std::size_t capacity = 256);  // rounded up to a power of two

  template <class... A>
  bool log(LogLevel level, const char* format, const A&... args) noexcept {
    static_assert(sizeof...(A) <= 4, "at most four arguments");
    LogRecord* r = claim();
    if (r == nullptr) return false;
    r->timeUs = monotonicNowUs();
    r->level = level;
    r->format = format;
    r->argCount = static_cast<std::uint8_t>(sizeof...(A));
    std::size_t i = 0;
    (set(r->args[i++], args), ...);
    publish();
    return true;
  }

  bool pop(LogRecord& out) noexcept;  // the drain side
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }
  // For the drain's wait: changes whenever a record is published or wake() is called.
  const std::atomic<std::uint64_t>& signal() const noexcept { return signal_; }
  void wake() noexcept {
    signal_.fetch_add(1, std::memory_order_release);
    signal_.notify_all();
  }

 private:
  LogRecord* claim() noexcept;
  void publish() noexcept;

  template <class T>
  static void set(LogArg& a, const T& v) noexcept {
    if constexpr (std::is_same_v<T, bool>) {
      a.kind = LogArg::Kind::Text;
      std::memcpy(a.text.data(), v ? "true" : "false", v ? 5 : 6);
    } else if constexpr (std::is_floating_point_v<T>) {
      a.kind = LogArg::Kind::Float;
      a.v.d = static_cast<double>(v);
    } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
      a.kind = LogArg::Kind::Int;
      a.v.i = static_cast<std::int64_t>(v);
    } else if constexpr (std::is_integral_v<T> || std::is_enum_v<T>) {
      a.kind = LogArg::Kind::Unsigned;
      a.v.u = static_cast<std::uint64_t>(v);
    } else {
      static_assert(std::is_convertible_v<const T&, std::string_view>, "integer, float or text");
      const std::string_view s = v;
      const std::size_t n = std::min(s.size(), a.text.size() - 1);
      a.kind = LogArg::Kind::Text;
      std::memcpy(a.text.data(), s.data(), n);
      a.text[n] = '\0';
    }
  }

  std::unique_ptr<LogRecord[]> ring_;
  std::size_t mask_;
  std::atomic<std::uint64_t> head_{0};  // next to read (drain)
  std::atomic<std::uint64_t> tail_{0};  // next to write (loop)
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> signal_{0};
};

enum class LogSink : std::uint8_t { Journal, Stderr };

// The journal when the service manager connected standard error to it (JOURNAL_STREAM is set),
// standard error otherwise.
LogSink defaultLogSink() noexcept;

class LogDrain {
 public:
  LogDrain(LogQueue& queue, LogSink sink);
  ~LogDrain();  // drains what is left, then stops
  LogDrain(const LogDrain&) = delete;
  LogDrain& operator=(const LogDrain&) = delete;

  // From any thread but the loop: formats and sends at once (may allocate, may block briefly).
  void write(LogLevel level, std::string_view message);
  std::uint64_t sentRecords() const noexcept { return sent_.load(); }

 private:
  void run();
  void send(LogLevel level, const std::string& message);

  LogQueue& queue_;
  LogSink sink_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> sent_{0};
  std::thread thread_;
};

}  // namespace tandem::service
