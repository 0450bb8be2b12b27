#include "loop/recording_saver.hpp"

#include <sys/eventfd.h>
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <filesystem>

#include "core/routine_file.hpp"
#include "io/atomic_file.hpp"
#include "io/sha256.hpp"
#include "routines/library.hpp"

namespace tandem::loop {

namespace {

template <std::size_t N>
void copyText(std::array<char, N>& to, std::string_view from) noexcept {
  const std::size_t n = std::min(from.size(), N - 1);
  std::copy_n(from.data(), n, to.begin());
  to[n] = '\0';
}

SavedTake refused(std::string_view name, const std::string& why) {
  SavedTake t;
  copyText(t.name, name);
  copyText(t.where, why);
  return t;
}

}  // namespace

std::string defaultTakeName(std::time_t when) {
  std::tm tm{};
  localtime_r(&when, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "Recorded %Y-%m-%d %H:%M", &tm);
  return buf;
}

RecordingSaver::RecordingSaver(std::string folder)
    : folder_(std::move(folder)), eventFd_(eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {
  thread_ = std::thread([this] { run(); });
}

RecordingSaver::~RecordingSaver() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
  if (eventFd_ >= 0) close(eventFd_);
}

void RecordingSaver::save(const record::RoutineRecorder& recorder) noexcept {
  {
    std::lock_guard lock(mutex_);
    job_ = &recorder;
    busy_.store(true);
    done_.store(false);
  }
  cv_.notify_all();
}

SavedTake RecordingSaver::saveNow(const record::RoutineRecorder& recorder) const {
  const std::string base = defaultTakeName(std::time(nullptr));
  auto dir = io::DirFd::open(folder_, true);
  if (!dir) return refused(base, dir.error().message);
  // A take never replaces a routine: the first free id of the default name.
  record::RoutineInfo info;
  info.name = base;
  info.author = "technician";
  info.description = "Recorded at the kiosk";
  for (int k = 2; k < 100 && std::filesystem::exists(std::filesystem::path(folder_) /
                                                     (record::routineIdFromName(info.name) +
                                                      routines::kRoutineExtension));
       ++k) {
    info.name = base + " (" + std::to_string(k) + ")";
  }
  auto routine = recorder.finish(info);
  if (!routine) return refused(info.name, routine.error().message);
  const std::string file = routine->id + routines::kRoutineExtension;
  const auto bytes = encodeRoutine(*routine, io::sha256Hex);
  if (auto w = io::writeFileAtomically(*dir, file, bytes); !w)
    return refused(info.name, w.error().message);
  // Read back as the library will: a file that does not decode is reported, not left to surprise.
  const std::string path = (std::filesystem::path(folder_) / file).string();
  auto back = io::readWholeFile(path, kMaxRoutineFileBytes);
  if (!back) return refused(info.name, back.error().message);
  if (auto d = decodeRoutine(std::as_bytes(std::span(back->data(), back->size())), io::sha256Hex);
      !d)
    return refused(info.name, path + " does not read back: " + d.error().message);
  SavedTake t;
  t.ok = true;
  copyText(t.name, routine->name);
  copyText(t.where, path);
  t.frames = routine->frames.size();
  t.steps = routine->steps.size();
  t.seconds = routine->durationSeconds();
  return t;
}

void RecordingSaver::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait(lock, [&] { return quit_ || job_ != nullptr; });
    if (quit_) return;
    const record::RoutineRecorder* job = job_;
    job_ = nullptr;
    lock.unlock();
    SavedTake t;
    try {
      t = saveNow(*job);
    } catch (const std::exception& e) {
      t = refused("", e.what());
    }
    if (t.ok)
      std::fprintf(stderr, "tandem: recorded routine saved to %s\n", t.where.data());
    else
      std::fprintf(stderr, "tandem: recorded routine not saved: %s\n", t.where.data());
    lock.lock();
    result_ = t;
    done_.store(true);
    busy_.store(false);
    const std::uint64_t one = 1;
    [[maybe_unused]] const auto w = write(eventFd_, &one, sizeof one);
  }
}

bool RecordingSaver::takeResult(const SavedTake*& out) noexcept {
  std::uint64_t n = 0;
  [[maybe_unused]] const auto r = read(eventFd_, &n, sizeof n);
  if (!done_.exchange(false)) return false;
  out = &result_;
  return true;
}

}  // namespace tandem::loop
