#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace tandem::test {
namespace {

// The counter itself must be able to fail: it sees operator new and malloc.
TEST(AllocationCounter, SeesNewAndMalloc) {
  if (!allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under ASan";
  AllocationCounter counter;
  auto p = std::make_unique<int>(3);
  // volatile keeps the compiler from eliding the malloc/free pair.
  void* volatile m = std::malloc(16);
  std::free(m);
  std::vector<int> v(10);
  EXPECT_EQ(counter.count(), 3u);
}

// The watched thread's allocations count, the caller's do not, and only while armed.
TEST(WatchedThreadAllocations, CountsTheWatchedThreadOnly) {
  if (!allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  std::thread::id watched{};
  const auto isWatched = [](const void* id) {
    return std::this_thread::get_id() == *static_cast<const std::thread::id*>(id);
  };
  WatchedThreadAllocations counter(isWatched, &watched);
  std::atomic<int> step{0};
  std::thread worker([&] {
    while (step.load() != 1) std::this_thread::yield();
    void* volatile m = std::malloc(16);  // armed: counted
    std::free(m);
    step.store(2);
    while (step.load() != 3) std::this_thread::yield();
    m = std::malloc(16);  // disarmed: not counted
    std::free(m);
    step.store(4);
  });
  watched = worker.get_id();
  counter.arm();
  auto own = std::make_unique<int>(1);  // the caller's thread: not counted
  step.store(1);
  while (step.load() != 2) std::this_thread::yield();
  counter.disarm();
  step.store(3);
  while (step.load() != 4) std::this_thread::yield();
  worker.join();
  EXPECT_EQ(counter.count(), 1u);
}

}  // namespace
}  // namespace tandem::test
