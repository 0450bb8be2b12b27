#pragma once
// Counts heap allocations made while armed (DESIGN.md "Memory"): the binary that links this gets
// a replacement global operator new and malloc that bump a counter when the calling thread has
// armed it, or when the calling thread is the one a WatchedThreadAllocations watches.

#include <cstddef>

namespace tandem::test {

// False under AddressSanitizer and ThreadSanitizer, which own malloc: the count is then not
// available.
bool allocationCountingAvailable();

class AllocationCounter {
 public:
  AllocationCounter();   // arms counting on this thread
  ~AllocationCounter();  // disarms
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  std::size_t count() const;
};

// Counts the allocations of a thread the test does not run on (the USB event thread), recognised
// by isWatched(context), which is called from inside malloc: it must not allocate. One at a time
// in a process. Counting runs between arm() and disarm(); the count adds up over the armings.
class WatchedThreadAllocations {
 public:
  using Predicate = bool (*)(const void* context);
  WatchedThreadAllocations(Predicate isWatched, const void* context);
  ~WatchedThreadAllocations();  // disarms and stops watching
  WatchedThreadAllocations(const WatchedThreadAllocations&) = delete;
  WatchedThreadAllocations& operator=(const WatchedThreadAllocations&) = delete;
  void arm();
  void disarm();
  std::size_t count() const;
};

}  // namespace tandem::test
