// The frame loop's workers and their handoff protocols (run under ThreadSanitizer by the tsan
// presets): the calibration worker (each solve its own generation, its own copy of the frames
// and the identities of the sensors they came from; a cancelled or superseded solve neither
// returned nor stored, nothing stored before the loop asks, and stored under its own solve's
// identities) and the grading worker (the end of a session closed off the loop, the same as on
// it).

#include <gtest/gtest.h>
#include <poll.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <vector>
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

// Two sensors as a solve is asked for them.
std::array<SensorIdentity, 2> identities(const std::string& second) {
  return {SensorIdentity{"A1", "1-1.2", Vec3(0, -9.8f, 0)},
          SensorIdentity{second, "1-1.3", Vec3(0, -9.8f, 0.2f)}};
}

// What the worker stored (on its thread), for the test's thread to read.
struct StoreCount {
  std::atomic<int> calls{0};
  std::mutex mutex;
  std::vector<SensorIdentity> sensors;  // of the last store
  CalibrationWorker::Store hook() {
    return [this](const Calibration&, std::span<const SensorIdentity> madeWith) {
      {
        std::lock_guard lock(mutex);
        sensors.assign(madeWith.begin(), madeWith.end());
      }
      ++calls;
    };
  }
  bool waitFor(int n) {
    for (int k = 0; k < 5000 && calls.load() < n; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return calls.load() >= n;
  }
  std::vector<SensorIdentity> stored() {
    std::lock_guard lock(mutex);
    return sensors;
  }
};

bool waitForResult(CalibrationWorker& w, CalibrationWorker::Solved& out) {
  for (int k = 0; k < 100; ++k) {
    if (!waitReadable(w.fd())) return false;
    if (w.takeResult(out)) return true;
  }
  return false;
}

TEST(CalibrationWorker, AResultIsStoredOnlyWhenTheLoopAsksAfterInstallingIt) {
  StoreCount stored;
  CalibrationWorker w(2, 60, stored.hook());
  const Calibrator c = filledCalibrator(60, 0.4f);
  w.solve(c, {}, std::nullopt, identities("B1"));
  ASSERT_TRUE(waitReadable(w.fd()));
  CalibrationWorker::Solved r;
  ASSERT_TRUE(w.takeResult(r));
  ASSERT_TRUE(*r.result) << r.result->error().message;
  EXPECT_FALSE(w.takeResult(r)) << "the same result twice";
  EXPECT_EQ(stored.calls.load(), 0) << "stored before the loop installed it";
  EXPECT_TRUE(w.store(r.generation, **r.result));
  EXPECT_TRUE(stored.waitFor(1));
  EXPECT_EQ(stored.calls.load(), 1);
}

// A sensor lost while solving: the solve is cancelled; its result is not handed back, and
// nothing is stored.
TEST(CalibrationWorker, ACancelledSolveIsNeitherReturnedNorStored) {
  StoreCount stored;
  CalibrationWorker w(2, 60, stored.hook());
  const Calibrator c = filledCalibrator(60, 0.4f);
  const std::uint64_t g = w.solve(c, {}, std::nullopt, identities("B1"));
  w.cancel();
  for (int k = 0; k < 5000 && w.busy(); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_FALSE(w.busy());
  CalibrationWorker::Solved r;
  EXPECT_FALSE(w.takeResult(r));
  EXPECT_FALSE(w.store(g, Calibration{}));
  EXPECT_EQ(stored.calls.load(), 0);
}

// The loop clears and refills its calibrator at once after a solve (a new calibration), and
// solves again: the first solve's result, arriving late, is never taken for the second's, and
// the second solves the second window's frames.
TEST(CalibrationWorker, EachSolveHasItsOwnGenerationAndFrames) {
  CalibrationWorker w(2, 60);
  Calibrator loopSide = filledCalibrator(60, 0.4f);
  const std::uint64_t first = w.solve(loopSide, {}, std::nullopt, identities("B1"));
  loopSide.clear();  // the loop's own: the worker solves its copy
  loopSide = filledCalibrator(60, -0.6f);
  w.cancel();  // the first is left
  const std::uint64_t second = w.solve(loopSide, {}, std::nullopt, identities("B1"));
  EXPECT_GT(second, first);
  CalibrationWorker::Solved r;
  ASSERT_TRUE(waitForResult(w, r));
  EXPECT_EQ(r.generation, second);
  ASSERT_TRUE(*r.result) << r.result->error().message;
  const auto direct = filledCalibrator(60, -0.6f).solve({}, std::nullopt);
  ASSERT_TRUE(direct);
  EXPECT_NEAR(((*r.result)->sensorToMain[1].translation - direct->sensorToMain[1].translation)
                  .norm(),
              0.0f, 1e-4f);
}

// The identities travel with the solve: a sensor swapped after the first solve was asked (and
// left) is stored as the one the second solve was asked with, whatever the loop's own copy says
// by the time the worker stores it.
TEST(CalibrationWorker, ACalibrationIsStoredUnderTheIdentitiesItsSolveWasAskedWith) {
  StoreCount stored;
  CalibrationWorker w(2, 60, stored.hook());
  const Calibrator c = filledCalibrator(60, 0.4f);
  auto asked = identities("B1");
  w.solve(c, {}, std::nullopt, asked);
  w.cancel();  // the sensor was swapped: a new collection, a new solve
  asked = identities("B2");
  w.solve(c, {}, std::nullopt, asked);
  asked = identities("B3");  // the loop's array is its own again at once
  CalibrationWorker::Solved r;
  ASSERT_TRUE(waitForResult(w, r));
  ASSERT_EQ(r.sensors.size(), 2u);
  EXPECT_EQ(r.sensors[1].serial, "B2");
  ASSERT_TRUE(r.sensors[1].gravity);
  EXPECT_TRUE(r.sensors[1].gravity->isApprox(Vec3(0, -9.8f, 0.2f)));
  ASSERT_TRUE(*r.result);
  ASSERT_TRUE(w.store(r.generation, **r.result));
  ASSERT_TRUE(stored.waitFor(1));
  const auto s = stored.stored();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].serial, "A1");
  EXPECT_EQ(s[0].port, "1-1.2");
  EXPECT_EQ(s[1].serial, "B2");
}

// A stale solve cannot store: once a newer solve was asked (or this one cancelled), storing the
// older generation stores nothing, so its identities never reach the file.
TEST(CalibrationWorker, AStaleSolveCannotStoreItsIdentities) {
  StoreCount stored;
  CalibrationWorker w(2, 60, stored.hook());
  const Calibrator c = filledCalibrator(60, 0.4f);
  w.solve(c, {}, std::nullopt, identities("B1"));
  CalibrationWorker::Solved old;
  ASSERT_TRUE(waitForResult(w, old));
  ASSERT_TRUE(*old.result);
  const Calibration solvedThen = **old.result;
  const std::uint64_t newer = w.solve(c, {}, std::nullopt, identities("B2"));
  EXPECT_FALSE(w.store(old.generation, solvedThen)) << "a superseded solve was stored";
  w.cancel();
  EXPECT_FALSE(w.store(newer, solvedThen)) << "a cancelled solve was stored";
  CalibrationWorker::Solved r;
  for (int k = 0; k < 5000 && w.busy(); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_FALSE(w.takeResult(r));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(stored.calls.load(), 0);
}

// A calibration installed just before the kiosk stops is still stored: the worker makes a
// pending store before it ends.
TEST(CalibrationWorker, APendingStoreIsMadeBeforeTheWorkerStops) {
  StoreCount stored;
  {
    CalibrationWorker w(2, 60, stored.hook());
    w.solve(filledCalibrator(60, 0.4f), {}, std::nullopt, identities("B1"));
    CalibrationWorker::Solved r;
    ASSERT_TRUE(waitForResult(w, r));
    ASSERT_TRUE(*r.result);
    ASSERT_TRUE(w.store(r.generation, **r.result));
  }
  EXPECT_EQ(stored.calls.load(), 1);
}

// A session's other closing work (the repetitions' search of the person's own motion) is done
// by the grading worker with the grader's close, on the worker's thread, never on the loop's;
// a Select job does not run it.
class ThreadRecordingCloser final : public SessionCloser {
 public:
  void closing() noexcept override {}
  void closeOffLoop() noexcept override {
    std::lock_guard lock(mutex);
    threads.push_back(std::this_thread::get_id());
  }
  void closed(SessionOutcome&) noexcept override {}
  std::mutex mutex;
  std::vector<std::thread::id> threads;
};

TEST(GradingWorker, TheSessionsOtherClosingWorkIsDoneOnTheWorkerWithTheClose) {
  std::vector<Routine> routines{test::standingRoutine("stand", 90)};
  GradingStage stage;
  ASSERT_TRUE(stage.configure(routines, 0));
  ThreadRecordingCloser closer;
  GradingWorker w(stage, &closer);
  ASSERT_TRUE(w.select(0));
  ASSERT_TRUE(waitReadable(w.fd()));
  ASSERT_EQ(w.takeDone(), GradingWorker::Job::Select);
  {
    std::lock_guard lock(closer.mutex);
    EXPECT_TRUE(closer.threads.empty()) << "a routine picked closes nothing";
  }
  stage.reset();
  for (const Skeleton& s : routines[0].frames) stage.push(s);
  ASSERT_TRUE(w.finish());
  ASSERT_TRUE(waitReadable(w.fd()));
  ASSERT_EQ(w.takeDone(), GradingWorker::Job::Finish);
  std::lock_guard lock(closer.mutex);
  ASSERT_EQ(closer.threads.size(), 1u);
  EXPECT_NE(closer.threads[0], std::this_thread::get_id());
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
