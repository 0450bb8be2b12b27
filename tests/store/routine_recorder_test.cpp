// Recording an expert: trimmed by start and stop, steps from the marks, a valid routine in the
// body frame; the loop's side allocates nothing.

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "core/routine_file.hpp"
#include "io/sha256.hpp"
#include "record/routine_recorder.hpp"
#include "synthetic_person.hpp"

namespace tandem::record {
namespace {

TEST(RoutineRecorder, TrimsMarksStepsAndMakesAValidRoutine) {
  const auto take = test::perform(test::armRaise, 150);  // 5 s at 30 Hz
  RoutineRecorder rec;
  ASSERT_TRUE(rec.configure(600));
  const std::int64_t t0 = take.front().timestampUs;
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    rec.start(t0 + 10 * kRoutineFramePeriodUs);
    for (std::size_t k = 0; k < take.size(); ++k) {
      if (k == 60) rec.markStep(take[k].timestampUs);
      if (k == 100) rec.markStep(take[k].timestampUs);
      rec.push(take[k]);
    }
    rec.stop(take[139].timestampUs);
    allocations = counter.count();
  }
  if (test::allocationCountingAvailable()) {
    EXPECT_EQ(allocations, 0u);
  }
  RoutineInfo info;
  info.name = "Arm raise, slow";
  info.captions = {"Stand", "Up"};
  auto r = rec.finish(info);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->id, "arm-raise-slow");
  EXPECT_EQ(r->frames.size(), 130u);  // frames 10..139
  ASSERT_EQ(r->steps.size(), 3u);
  EXPECT_EQ(r->steps[0].firstFrame, 0u);
  EXPECT_EQ(r->steps[0].lastFrame, 49u);
  EXPECT_EQ(r->steps[0].caption, "Stand");
  EXPECT_EQ(r->steps[1].firstFrame, 50u);
  EXPECT_EQ(r->steps[1].caption, "Up");
  EXPECT_EQ(r->steps[2].firstFrame, 90u);
  EXPECT_EQ(r->steps[2].lastFrame, 129u);
  EXPECT_EQ(r->steps[2].caption, "Step 3");
  const auto file = encodeRoutine(*r, io::sha256Hex);
  EXPECT_TRUE(decodeRoutine(file, io::sha256Hex));
}

TEST(RoutineRecorder, RefusesAnUnstoppedShortOrOverlongTake) {
  const auto take = test::perform(test::armRaise, 40);
  RoutineRecorder rec;
  ASSERT_TRUE(rec.configure(35));
  rec.start(take.front().timestampUs);
  for (const auto& f : take) rec.push(f);
  RoutineInfo info;
  info.name = "x";
  EXPECT_EQ(rec.finish(info).error().message, "the take was not stopped");
  rec.stop(take.back().timestampUs);
  EXPECT_EQ(rec.finish(info).error().message, "the take ran past 35 frames; record a shorter one");
  rec.start(take.front().timestampUs);
  for (std::size_t k = 0; k < 20; ++k) rec.push(take[k]);
  rec.stop(take[19].timestampUs);
  EXPECT_EQ(rec.finish(info).error().message, "the take is shorter than a second");
}

}  // namespace
}  // namespace tandem::record
