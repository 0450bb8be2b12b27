// The frame loop's workers and their handoff protocols (run under ThreadSanitizer by the tsan
// presets): the calibration worker (each solve its own generation and its own copy of the
// frames, a cancelled or superseded solve neither returned nor stored, nothing stored before the
// loop asks) and the grading worker (the end of a session closed off the loop, the same as on it).

#include <gtest/gtest.h>
#include <poll.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "kiosk_harness.hpp"
#include "loop/calibration_worker.hpp"
#include "loop/grading_worker.hpp"
#include "loop/virtual_routine.hpp"

namespace tandem::loop {
namespace {

// Two sensors watching the same person, the second turned 40 degrees and moved.
Calibrator filledCalibrator(std::size_t frames, float shiftM) {
  auto routine = virtualRoutine(virt::Exercise::BarCurl, 4.0);
  EXPECT_TRUE(routine) << routine.error().message;
  RigidTransform t;
  t.rotation = Eigen::AngleAxisf(0.7f, Vec3::UnitY()).toRotationMatrix();
  t.translation = Vec3(shiftM, 0.0f, 0.3f);
  Calibrator c(2, frames);
  for (std::size_t k = 0; k < frames && k < routine->frames.size(); ++k) {
    Skeleton front = routine->frames[k];
    for (auto& p : front.position) p.z() += 2.5f;
    const std::array<Skeleton, 2> pair = {front, transformed(front, t)};
    c.add(pair);
  }
  return c;
}

bool waitReadable(int fd) {
  pollfd p{fd, POLLIN, 0};
  return poll(&p, 1, 10'000) == 1;
}

struct StoreCount {
  std::atomic<int> calls{0};
  CalibrationWorker::Store hook() {
    return [this](const Calibration&, std::span<const std::optional<Vec3>>) { ++calls; };
  }
};

TEST(CalibrationWorker, AResultIsStoredOnlyWhenTheLoopAsksAfterInstallingIt) {
  StoreCount stored;
  CalibrationWorker w(2, 60, stored.hook());
  const Calibrator c = filledCalibrator(60, 0.4f);
  w.solve(c, {}, std::nullopt);
  ASSERT_TRUE(waitReadable(w.fd()));
  const Result<Calibration>* r = nullptr;
  ASSERT_TRUE(w.takeResult(r));
  ASSERT_TRUE(*r) << (*r).error().message;
  EXPECT_FALSE(w.takeResult(r)) << "the same result twice";
  EXPECT_EQ(stored.calls.load(), 0) << "stored before the loop installed it";
  const std::array<std::optional<Vec3>, 2> gravity{};
  w.store(**r, gravity);
  for (int k = 0; k < 1000 && stored.calls.load() == 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(stored.calls.load(), 1);
}

// A sensor lost while solving: the solve is cancelled; its result is not handed back, and
// nothing is stored.
TEST(CalibrationWorker, ACancelledSolveIsNeitherReturnedNorStored) {
  StoreCount stored;
  CalibrationWorker w(2, 60, stored.hook());
  const Calibrator c = filledCalibrator(60, 0.4f);
  w.solve(c, {}, std::nullopt);
  w.cancel();
  for (int k = 0; k < 5000 && w.busy(); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_FALSE(w.busy());
  const Result<Calibration>* r = nullptr;
  EXPECT_FALSE(w.takeResult(r));
  EXPECT_EQ(stored.calls.load(), 0);
}

// The loop clears and refills its calibrator at once after a solve (a new calibration), and
// solves again: the first solve's result, arriving late, is never taken for the second's, and
// the second solves the second window's frames.
TEST(CalibrationWorker, EachSolveHasItsOwnGenerationAndFrames) {
  CalibrationWorker w(2, 60);
  Calibrator loopSide = filledCalibrator(60, 0.4f);
  const std::uint64_t first = w.solve(loopSide, {}, std::nullopt);
  loopSide.clear();  // the loop's own: the worker solves its copy
  loopSide = filledCalibrator(60, -0.6f);
  w.cancel();  // the first is left
  const std::uint64_t second = w.solve(loopSide, {}, std::nullopt);
  EXPECT_GT(second, first);
  const Result<Calibration>* r = nullptr;
  bool got = false;
  for (int k = 0; k < 100 && !got; ++k) {
    if (!waitReadable(w.fd())) break;
    got = w.takeResult(r);
  }
  ASSERT_TRUE(got);
  ASSERT_TRUE(*r) << (*r).error().message;
  const auto direct = filledCalibrator(60, -0.6f).solve({}, std::nullopt);
  ASSERT_TRUE(direct);
  EXPECT_NEAR(((*r)->sensorToMain[1].translation - direct->sensorToMain[1].translation).norm(), 0.0f,
              1e-4f);
}

// The end of a session closed on the grading worker is the close on the loop.
TEST(GradingWorker, TheSessionClosedOffTheLoopIsTheSameAsOnIt) {
  auto routine = virtualRoutine(virt::Exercise::BarCurl, 6.0);
  ASSERT_TRUE(routine) << routine.error().message;
  std::vector<Routine> routines{*routine, test::standingRoutine("stand", 90)};
  GradingStage onLoop, offLoop;
  ASSERT_TRUE(onLoop.configure(routines, 0));
  ASSERT_TRUE(offLoop.configure(routines, 0));
  GradingWorker w(offLoop);
  ASSERT_TRUE(w.select(0));
  EXPECT_FALSE(w.select(1)) << "a second job while one is in flight";
  ASSERT_TRUE(waitReadable(w.fd()));
  ASSERT_EQ(w.takeDone(), GradingWorker::Job::Select);
  EXPECT_FALSE(w.busy());
  onLoop.reset();
  offLoop.reset();
  for (const Skeleton& s : routine->frames) {
    onLoop.push(s);
    offLoop.push(s);
  }
  onLoop.finish();
  ASSERT_TRUE(w.finish());
  EXPECT_TRUE(w.busy());
  ASSERT_TRUE(waitReadable(w.fd()));
  ASSERT_EQ(w.takeDone(), GradingWorker::Job::Finish);
  EXPECT_EQ(w.takeDone(), GradingWorker::Job::None);
  EXPECT_FLOAT_EQ(offLoop.sessionCost(), onLoop.sessionCost());
  for (std::size_t l = 0; l < kLimbCount; ++l)
    EXPECT_FLOAT_EQ(offLoop.limbScores()[l], onLoop.limbScores()[l]) << l;
}

}  // namespace
}  // namespace tandem::loop
