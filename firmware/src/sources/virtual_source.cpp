#include "sources/virtual_source.hpp"

#include <sys/eventfd.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace tandem::sources {

VirtualSource::VirtualSource(const virt::VirtualRoom& room,
                             const virt::VirtualKinectOptions& options, SourceLevel level,
                             loop::Clock& clock)
    : kinect_(room, options), level_(level), clock_(clock), gravity_(kinect_.gravity()) {
  const Intrinsics in = kinect_.intrinsics();
  slot_.configure([&](SensorFrame& f) {
    if (level_ == SourceLevel::Depth) f.depth.configure(in);
  });
  eventFd_ = eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  serialNow_ = kinect_.info().serial;
}

VirtualSource::~VirtualSource() {
  stop();
  if (eventFd_ >= 0) close(eventFd_);
}

Result<void> VirtualSource::start() {
  if (thread_.joinable()) return {};
  if (eventFd_ < 0) return fail(ErrorCode::Io, std::string("eventfd: ") + std::strerror(errno));
  // Registered here, before the loop's first wait, so that simulated time cannot run ahead of it.
  const int token = clock_.registerProducer();
  if (token < 0) return fail(ErrorCode::InvalidArgument, "too many producer threads on one clock");
  stop_.store(false);
  state_.store(SensorState::Streaming);
  thread_ = std::thread([this, token] { run(token); });
  return {};
}

void VirtualSource::stop() noexcept {
  if (!thread_.joinable()) return;
  stop_.store(true);
  clock_.wake();
  thread_.join();
  state_.store(SensorState::Stopped);
}

void VirtualSource::setPresent(bool present) noexcept {
  present_.store(present);
}

void VirtualSource::replaceWith(const std::string& serial) {
  {
    std::lock_guard lock(identityMutex_);
    if (serial == serialNow_) return;
    serialNow_ = serial;
  }
  replaced_.store(true);
}

void VirtualSource::identityNow(std::string& serial, std::string& bus) const noexcept {
  {
    std::lock_guard lock(identityMutex_);
    serial.assign(serialNow_);
  }
  bus.assign(kinect_.info().bus);
}

void VirtualSource::run(int token) noexcept {
  const std::int64_t now = clock_.nowUs();
  std::uint64_t k = now <= 0 ? 0 : static_cast<std::uint64_t>(now / virt::kFramePeriodUs) + 1;
  bool wasPresent = true;
  while (clock_.sleepUntil(token, kinect_.frameTimeUs(k), stop_)) {
    const bool isPresent = present_.load();
    if (!isPresent) {
      state_.store(SensorState::Disconnected);
      wasPresent = false;
      ++k;
      continue;
    }
    if (!wasPresent) {
      reconnects_.fetch_add(1);
      state_.store(SensorState::Streaming);
      wasPresent = true;
    }
    kinect_.renderFrame(k);
    SensorFrame& f = slot_.back();
    f.skeleton = kinect_.sdkSkeleton();
    if (level_ == SourceLevel::Depth) {
      const auto mm = kinect_.renderer().millimetres();
      std::copy(mm.begin(), mm.end(), f.depth.millimetres.begin());
      f.depth.timestampUs = kinect_.truth().timestampUs;
      f.depth.sequence = static_cast<std::uint32_t>(k);
    }
    f.timestampUs = kinect_.truth().timestampUs;
    f.sequence = static_cast<std::uint32_t>(k);
    f.arrivalNs = monotonicNowNs();
    if (slot_.publish()) dropped_.fetch_add(1);
    frames_.fetch_add(1);
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto w = write(eventFd_, &one, sizeof one);
    // Behind (a slow machine): skip to the frame due now, counting what was skipped.
    const std::int64_t t = clock_.nowUs();
    const std::uint64_t due = t <= 0 ? 0 : static_cast<std::uint64_t>(t / virt::kFramePeriodUs);
    if (due > k + 1) dropped_.fetch_add(due - k - 1);
    k = std::max(k + 1, due);
  }
  clock_.unregisterProducer(token);
}

bool VirtualSource::take(SensorFrame& out) noexcept {
  std::uint64_t drained = 0;
  [[maybe_unused]] const auto r = read(eventFd_, &drained, sizeof drained);
  if (!slot_.take()) return false;
  const SensorFrame& f = slot_.front();
  out.skeleton = f.skeleton;
  if (level_ == SourceLevel::Depth &&
      out.depth.millimetres.size() == f.depth.millimetres.size()) {
    std::copy(f.depth.millimetres.begin(), f.depth.millimetres.end(),
              out.depth.millimetres.begin());
    out.depth.intrinsics = f.depth.intrinsics;
    out.depth.timestampUs = f.depth.timestampUs;
    out.depth.sequence = f.depth.sequence;
  }
  out.timestampUs = f.timestampUs;
  out.arrivalNs = f.arrivalNs;
  out.sequence = f.sequence;
  return true;
}

SensorCounters VirtualSource::counters() const noexcept {
  SensorCounters c;
  c.frames = frames_.load();
  c.dropped = dropped_.load();
  c.reconnects = reconnects_.load();
  c.state = state_.load();
  return c;
}

}  // namespace tandem::sources
