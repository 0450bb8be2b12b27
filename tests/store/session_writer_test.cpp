// The writer thread: sessions handed over by the loop reach the database; the loop's side never
// allocates and never waits; a full queue drops and counts.

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>

#include "alloc_counter.hpp"
#include "store/session_writer.hpp"
#include "store_fixtures.hpp"

namespace tandem::store {
namespace {

TEST(SessionWriter, EverySubmittedSessionIsCommitted) {
  const auto dir = test::scratchDir("writer");
  const std::string path = sessionDbPath(dir.string());
  auto w = SessionWriter::start(path, 4);
  ASSERT_TRUE(w) << w.error().message;
  std::size_t accepted = 0;
  for (std::uint64_t k = 0; k < 20; ++k) {
    while (!(*w)->submit(test::sessionNumber(k))) (*w)->drain();  // a test may wait; the loop not
    ++accepted;
  }
  (*w)->drain();
  EXPECT_EQ((*w)->committed(), 20u);
  EXPECT_EQ((*w)->failed(), 0u);
  w->reset();
  auto db = SessionDb::open(path);
  ASSERT_TRUE(db);
  auto s = db->sessions();
  ASSERT_TRUE(s);
  ASSERT_EQ(s->size(), 20u);
  for (std::uint64_t k = 0; k < 20; ++k) EXPECT_EQ((*s)[k].record, test::sessionNumber(k));
}

TEST(SessionWriter, SubmitAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting unavailable";
  const auto dir = test::scratchDir("writer-alloc");
  auto w = SessionWriter::start(sessionDbPath(dir.string()), 64);
  ASSERT_TRUE(w);
  const SessionRecord s = test::sessionNumber(3);
  std::size_t allocations = 0;
  {
    test::AllocationCounter counter;
    for (int k = 0; k < 50; ++k) (*w)->submit(s);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u);
  (*w)->drain();
  EXPECT_EQ((*w)->committed() + (*w)->dropped(), 50u);
}

TEST(SessionWriter, AFullQueueDropsAndCountsWithoutWaiting) {
  const auto dir = test::scratchDir("writer-full");
  std::mutex gate;
  gate.lock();  // holds the writer inside its first commit callback
  auto w =
      SessionWriter::start(sessionDbPath(dir.string()), 2, [&](std::int64_t, const SessionRecord&) {
        gate.lock();
        gate.unlock();
      });
  ASSERT_TRUE(w);
  ASSERT_TRUE((*w)->submit(test::sessionNumber(0)));
  while ((*w)->committed() == 0) std::this_thread::yield();  // the writer is now held
  EXPECT_TRUE((*w)->submit(test::sessionNumber(1)));
  EXPECT_TRUE((*w)->submit(test::sessionNumber(2)));
  EXPECT_FALSE((*w)->submit(test::sessionNumber(3)));
  EXPECT_EQ((*w)->dropped(), 1u);
  gate.unlock();
  (*w)->drain();
  EXPECT_EQ((*w)->committed(), 3u);
}

}  // namespace
}  // namespace tandem::store
