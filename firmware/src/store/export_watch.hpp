#pragma once
// The last stick export's outcome for the kiosk's screen, read off the frame loop: a thread looks
// at <state>/export-status (export_status.hpp) once a second and, when a new one was written
// since the kiosk started, decodes it into fixed storage that the loop copies without allocating.
// A status older than the kiosk is not shown (it was seen, or nobody waited for it).
// \context latest() and version(): the frame loop (never block, never allocate). start() and the
// destructor: the owning thread.

#include <sys/stat.h>

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>

#include "core/result.hpp"
#include "store/export_status.hpp"

namespace tandem::store {

struct ExportNotice {
  std::uint64_t version = 0;  // bumped by each new status (0: none since start)
  ExportOutcome outcome = ExportOutcome::Failed;
  std::size_t reports = 0;
  std::size_t sessions = 0;
  std::array<char, kExportReasonMax + 1> reason{};  // NUL-terminated
  std::string_view reasonView() const noexcept {
    return {reason.data(), std::char_traits<char>::length(reason.data())};
  }
};

class ExportWatch {
 public:
  static Result<std::unique_ptr<ExportWatch>> start(const std::string& stateDir,
                                                    std::int64_t pollMs = 1000);
  ~ExportWatch();
  ExportWatch(const ExportWatch&) = delete;
  ExportWatch& operator=(const ExportWatch&) = delete;

  std::uint64_t version() const noexcept { return version_.load(std::memory_order_acquire); }
  // Copies the notice when it is newer than haveVersion; false when it is not, or while the
  // watcher is replacing it this instant (try again later).
  bool latest(ExportNotice& out, std::uint64_t haveVersion) const noexcept;

 private:
  struct Stamp {
    bool exists = false;
    ino_t inode = 0;
    std::int64_t mtimeNs = 0;
    off_t size = 0;
    bool operator==(const Stamp&) const = default;
  };
  ExportWatch(std::string path, std::int64_t pollMs);
  Stamp stampNow() const;
  void run();
  void look();

  std::string path_;
  std::int64_t pollMs_;
  Stamp seen_;
  mutable std::mutex lock_;  // the loop only try_locks it
  ExportNotice notice_;
  std::atomic<std::uint64_t> version_{0};
  std::mutex wakeLock_;
  std::condition_variable wake_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace tandem::store
