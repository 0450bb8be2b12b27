#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TANDEM_COUNT_ALLOCATIONS 0
#else
#define TANDEM_COUNT_ALLOCATIONS 1
#endif

namespace {
thread_local bool armed = false;
thread_local std::size_t allocations = 0;

// The watched thread's counter is read and armed from another thread: atomics, relaxed (the test
// orders its reads by joining or waiting on the code it watches).
std::atomic<tandem::test::WatchedThreadAllocations::Predicate> watchedPredicate{nullptr};
std::atomic<const void*> watchedContext{nullptr};
std::atomic<bool> watchedArmed{false};
std::atomic<std::size_t> watchedAllocations{0};

[[maybe_unused]] void note() {
  if (armed) ++allocations;
  if (!watchedArmed.load(std::memory_order_relaxed)) return;
  const auto isWatched = watchedPredicate.load(std::memory_order_relaxed);
  if (isWatched && isWatched(watchedContext.load(std::memory_order_relaxed)))
    watchedAllocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace tandem::test {

bool allocationCountingAvailable() {
  return TANDEM_COUNT_ALLOCATIONS != 0;
}

AllocationCounter::AllocationCounter() {
  allocations = 0;
  armed = true;
}
AllocationCounter::~AllocationCounter() {
  armed = false;
}
std::size_t AllocationCounter::count() const {
  return allocations;
}

WatchedThreadAllocations::WatchedThreadAllocations(Predicate isWatched, const void* context) {
  watchedArmed.store(false);
  watchedAllocations.store(0);
  watchedContext.store(context);
  watchedPredicate.store(isWatched);
}
WatchedThreadAllocations::~WatchedThreadAllocations() {
  watchedArmed.store(false);
  watchedPredicate.store(nullptr);
  watchedContext.store(nullptr);
}
void WatchedThreadAllocations::arm() {
  watchedArmed.store(true);
}
void WatchedThreadAllocations::disarm() {
  watchedArmed.store(false);
}
std::size_t WatchedThreadAllocations::count() const {
  return watchedAllocations.load();
}

}  // namespace tandem::test

#if TANDEM_COUNT_ALLOCATIONS
// glibc's own entry points, so that malloc, calloc and realloc from C code and from Eigen are
// counted as well as operator new.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* __libc_memalign(std::size_t, std::size_t);
extern "C" void __libc_free(void*);

extern "C" void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  note();
  return __libc_realloc(p, size);
}
extern "C" void free(void* p) {
  __libc_free(p);
}
extern "C" int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
extern "C" void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}

void* operator new(std::size_t size) {
  void* p = malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void* operator new(std::size_t size, std::align_val_t align) {
  void* p = aligned_alloc(static_cast<std::size_t>(align), size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return operator new(size, align);
}
void operator delete(void* p) noexcept {
  free(p);
}
void operator delete[](void* p) noexcept {
  free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  free(p);
}
#endif
