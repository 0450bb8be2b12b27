#include "app/png_tap.hpp"

#include <cstdio>
#include <cstring>

#include "display/png_writer.hpp"

namespace tandem::app {

PngTap::PngTap(display::OffscreenBackend& backend, std::string dir)
    : backend_(backend), dir_(std::move(dir)) {
  const auto bytes = static_cast<std::size_t>(backend.size().width) *
                     static_cast<std::size_t>(backend.size().height) * 4;
  for (Job& j : jobs_) j.rgba.resize(bytes);
  thread_ = std::thread([this] { run(); });
}

PngTap::~PngTap() {
  finish();
}

void PngTap::finish() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

bool PngTap::capture(const char* name) noexcept {
  Job* free = nullptr;
  {
    std::lock_guard lock(mutex_);
    for (Job& j : jobs_)
      if (!j.queued) {
        free = &j;
        break;
      }
    if (!free) {
      ++skipped_;
      return false;
    }
  }
  backend_.readPixels(free->rgba);  // the buffer has its size: no allocation
  std::snprintf(free->name.data(), free->name.size(), "%s", name);
  {
    std::lock_guard lock(mutex_);
    free->queued = true;
  }
  cv_.notify_all();
  return true;
}

void PngTap::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    Job* job = nullptr;
    cv_.wait(lock, [&] {
      for (Job& j : jobs_)
        if (j.queued) return true;
      return quit_;
    });
    for (Job& j : jobs_)
      if (j.queued) {
        job = &j;
        break;
      }
    if (!job) return;  // quit and nothing left
    lock.unlock();
    const auto ok = display::writePng(dir_ + "/" + job->name.data(), backend_.size(), job->rgba);
    lock.lock();
    if (ok)
      ++written_;
    else
      ++failed_;
    job->queued = false;
  }
}

}  // namespace tandem::app
