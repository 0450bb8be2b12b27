#include "store/export_watch.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "io/atomic_file.hpp"

namespace tandem::store {

Result<std::unique_ptr<ExportWatch>> ExportWatch::start(const std::string& stateDir,
                                                        std::int64_t pollMs) {
  const std::string path = (std::filesystem::path(stateDir) / kExportStatusFile).string();
  std::unique_ptr<ExportWatch> w(new ExportWatch(path, std::max<std::int64_t>(pollMs, 1)));
  w->seen_ = w->stampNow();  // what is there already is not news
  w->thread_ = std::thread([p = w.get()] { p->run(); });
  return w;
}

ExportWatch::ExportWatch(std::string path, std::int64_t pollMs)
    : path_(std::move(path)), pollMs_(pollMs) {}

ExportWatch::~ExportWatch() {
  {
    std::lock_guard g(wakeLock_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

bool ExportWatch::latest(ExportNotice& out, std::uint64_t haveVersion) const noexcept {
  if (version() == haveVersion) return false;
  std::unique_lock g(lock_, std::try_to_lock);
  if (!g.owns_lock()) return false;
  out = notice_;
  return true;
}

ExportWatch::Stamp ExportWatch::stampNow() const {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) return {};
  return {true, st.st_ino,
          static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1'000'000'000 + st.st_mtim.tv_nsec,
          st.st_size};
}

void ExportWatch::run() {
  std::unique_lock g(wakeLock_);
  while (!stop_) {
    g.unlock();
    look();
    g.lock();
    wake_.wait_for(g, std::chrono::milliseconds(pollMs_), [this] { return stop_; });
  }
}

// The export replaces the file by a rename: a new inode (or time) is a new status.
void ExportWatch::look() {
  const Stamp now = stampNow();
  if (now == seen_) return;
  seen_ = now;
  if (!now.exists) return;
  auto text = io::readWholeFile(path_, 4096);
  if (!text) return;
  const auto status = decodeExportStatus(*text);
  if (!status) return;
  std::lock_guard g(lock_);
  notice_.outcome = status->outcome;
  notice_.reports = status->reports;
  notice_.sessions = status->sessions;
  const std::size_t n = std::min(status->reason.size(), notice_.reason.size() - 1);
  std::copy_n(status->reason.data(), n, notice_.reason.data());
  notice_.reason[n] = '\0';
  notice_.version = version_.load(std::memory_order_relaxed) + 1;
  version_.store(notice_.version, std::memory_order_release);
}

}  // namespace tandem::store
