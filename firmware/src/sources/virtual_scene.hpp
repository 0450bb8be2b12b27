#pragma once
// The demo's room (and the end-to-end tests'): one virtual person, several virtual Kinects
// around them, at skeleton level or at depth level (then through body tracking). The person stands
// in the start pose (the calibration pose) until told to begin, then performs the exercise
// (correctly or with its mistake) in loop time: they react to the countdown as a person would.
// \context create() and the setters from the control thread or the loop thread (an atomic);
// the sources' frames come from their own threads.

#include <atomic>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "loop/clock.hpp"
#include "sources/virtual_source.hpp"
#include "virtual_kinect/motion.hpp"

namespace tandem::sources {

struct SceneOptions {
  virt::Exercise exercise = virt::Exercise::BarCurl;
  bool mistake = false;
  std::uint64_t person = 3;  // not the expert (seed 0): another size and tempo
  std::vector<std::string> placements = {"front", "left45"};
  SourceLevel level = SourceLevel::Skeleton;
  Intrinsics intrinsics = virt::kinectV1Intrinsics();
};

// A performance that waits: the start pose until begin(), then the clip from its beginning.
class WaitingPerson final : public virt::MotionSource {
 public:
  explicit WaitingPerson(std::shared_ptr<const virt::Performance> performance)
      : perf_(std::move(performance)) {}
  std::array<Vec3, kJointCount> jointsAt(double seconds) const noexcept override {
    const double start = startS_.load(std::memory_order_relaxed);
    return perf_->jointsAt(seconds < start ? 0.0 : seconds - start);
  }
  const virt::BodyShape& shape() const noexcept override { return perf_->shape(); }
  void begin(double atSeconds) noexcept { startS_.store(atSeconds); }
  void standStill() noexcept { startS_.store(1e30); }

 private:
  std::shared_ptr<const virt::Performance> perf_;
  std::atomic<double> startS_{1e30};
};

class Scene {
 public:
  static Result<std::unique_ptr<Scene>> create(loop::Clock& clock, const SceneOptions& options);
  // The same room around another person (a test's own motion, which the test keeps and drives):
  // the options' exercise and mistake are not used, and person() must not be called.
  static Result<std::unique_ptr<Scene>> create(loop::Clock& clock, const SceneOptions& options,
                                               std::shared_ptr<const virt::MotionSource> person);

  std::span<FrameSource* const> sources() const noexcept { return pointers_; }
  VirtualSource& sensor(std::size_t i) noexcept { return *sensors_[i]; }
  WaitingPerson& person() noexcept { return *person_; }

 private:
  Scene() = default;
  std::shared_ptr<WaitingPerson> person_;
  std::unique_ptr<virt::VirtualRoom> room_;
  std::vector<std::unique_ptr<VirtualSource>> sensors_;
  std::vector<FrameSource*> pointers_;
};

}  // namespace tandem::sources
