#pragma once
// Saving a take of the technician mode off the frame loop (SPEC §9): the recorder's frames made a
// routine (trimmed, steps from the marks, the expert's body frame, validated), named by default
// with the date and time, written atomically into the box's own routine folder, read back and
// decoded as the library will read it. A routine in that folder is trusted on this box only (the
// library reads the box's folder without signatures: only signed bundles and the box's own
// recordings are ever written there); to bring it to another box, sign it (`tandem sign`).
// \context save(), fd(), takeResult() from the loop thread; the work on the saver's thread.

#include <array>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "record/routine_recorder.hpp"

namespace tandem::loop {

struct SavedTake {
  bool ok = false;
  std::array<char, 128> name{};   // the routine's name, e.g. "Recorded 2026-12-15 08:12"
  std::array<char, 512> where{};  // ok: the file written; else the reason (NUL-terminated)
  std::size_t frames = 0, steps = 0;
  double seconds = 0;
};

class RecordingSaver {
 public:
  explicit RecordingSaver(std::string folder);
  ~RecordingSaver();
  RecordingSaver(const RecordingSaver&) = delete;
  RecordingSaver& operator=(const RecordingSaver&) = delete;

  // Starts saving the stopped take; the recorder must not be touched until the result is taken.
  void save(const record::RoutineRecorder& recorder) noexcept;
  int fd() const noexcept { return eventFd_; }
  bool busy() const noexcept { return busy_.load(); }
  // After fd() was readable: the outcome, in fixed storage. False when there is none.
  bool takeResult(const SavedTake*& out) noexcept;
  const std::string& folder() const noexcept { return folder_; }

 private:
  void run();
  SavedTake saveNow(const record::RoutineRecorder& recorder) const;

  std::string folder_;
  int eventFd_ = -1;
  std::mutex mutex_;
  std::condition_variable cv_;
  const record::RoutineRecorder* job_ = nullptr;
  bool quit_ = false;
  std::atomic<bool> busy_{false};
  std::atomic<bool> done_{false};
  SavedTake result_;
  std::thread thread_;
};

// "Recorded 2026-12-15 08:12" (local time), the id "recorded-2026-12-15-08-12", with "-2", "-3"...
// when a routine of that id is already in the folder.
std::string defaultTakeName(std::time_t when);

}  // namespace tandem::loop
