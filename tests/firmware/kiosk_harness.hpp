#pragma once
// What the kiosk's loop-level tests share: a scratch folder, a screen that takes every frame at
// once (the screens are filled as in the kiosk; nothing is rasterised), an observer that starts
// the virtual person when a session or a take begins, a watchdog that notes its feeds, and a
// person standing still at 2.5 m.

#include <unistd.h>
#include <filesystem>
#include <string>
#include <vector>

#include "core/routine.hpp"
#include "sources/virtual_scene.hpp"
#include "loop/clock.hpp"
#include "loop/loop_ports.hpp"

namespace tandem::test {

inline std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("tandem-kiosk-" + std::to_string(::getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

class InstantScreen final : public loop::ScreenSink {
 public:
  bool busy() const noexcept override { return false; }
  int completionFd() const noexcept override { return -1; }
  bool show(const display::Screen&) noexcept override {
    ++shown;
    return true;
  }
  bool onCompletion() noexcept override { return true; }
  std::uint64_t failures() const noexcept override { return 0; }
  std::uint64_t shown = 0;
};

// The person exercises from the start of each session (or take) and stands still after it, as
// the demo's person does.
template <class Person>
class PersonCue final : public loop::LoopObserver {
 public:
  explicit PersonCue(Person& p) : person_(p) {}
  void onState(kiosk::State, kiosk::State to, std::int64_t nowUs) noexcept override {
    if (to == kiosk::State::Session) person_.begin(static_cast<double>(nowUs) * 1e-6);
    if (to == kiosk::State::Result) person_.standStill();
    if (to == kiosk::State::Result) ++results;
  }
  int results = 0;

 private:
  Person& person_;
};

// A routine of a person standing still, `frames` long (quick to grade; the cost is no matter).
inline Routine standingRoutine(const std::string& id, std::size_t frames) {
  Routine r;
  r.id = id;
  r.name = "Stand " + id;
  Skeleton s;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    s.position[j] = Vec3(0.01f * static_cast<float>(j % 5), 0.05f * static_cast<float>(j), 0.0f);
    s.state[j] = TrackingState::Tracked;
  }
  for (std::size_t k = 0; k < frames; ++k) {
    s.timestampUs = static_cast<std::int64_t>(k) * 33'333;
    r.frames.push_back(s);
  }
  return r;
}

// Notes when the loop readied and fed it (on the loop's clock).
class CountingWatchdog final : public loop::WatchdogPort {
 public:
  explicit CountingWatchdog(const loop::Clock& c) : clock_(c) {}
  void ready() noexcept override { readied = true; }
  void feed() noexcept override {
    ++feeds;
    lastFeedUs = clock_.nowUs();
  }
  void stopping() noexcept override {}
  bool readied = false;
  std::uint64_t feeds = 0;
  std::int64_t lastFeedUs = -1;

 private:
  const loop::Clock& clock_;
};

// A recording of a person standing still in the routine's start pose, 2.5 m from the sensor.
inline std::vector<Skeleton> standingRecording(std::size_t frames) {
  std::vector<Skeleton> out = standingRoutine("stand", frames).frames;
  for (auto& st : out)
    for (auto& p : st.position) p.z() += 2.5f;
  return out;
}

}  // namespace tandem::test
