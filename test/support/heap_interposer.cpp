// host-nomalloc only: replaces glibc's malloc family in the test binary (glibc supports replacing malloc
// by defining these symbols) and forwards to glibc's own implementations, exported as __libc_*.
// While counting is on, each call is counted; nothing else changes. CppUTest defines the global
// operator new itself (so a project cannot), but it allocates through malloc, so `new` is counted here.
#include <atomic>
#include <cstddef>

#include "heap_counters.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::size_t> g_allocations{0};
std::atomic<std::size_t> g_releases{0};

inline void countAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  countAllocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  countAllocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  countAllocation();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  countAllocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  countAllocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  countAllocation();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void free(void* p) {
  if (p != nullptr && g_counting.load(std::memory_order_relaxed)) {
    g_releases.fetch_add(1, std::memory_order_relaxed);
  }
  __libc_free(p);
}
}

namespace irbnav::test {
void setHeapCounting(bool on) { g_counting.store(on, std::memory_order_relaxed); }
std::size_t heapAllocationCount() { return g_allocations.load(std::memory_order_relaxed); }
std::size_t heapReleaseCount() { return g_releases.load(std::memory_order_relaxed); }
bool heapCountingAvailable() { return true; }
}  // namespace irbnav::test
