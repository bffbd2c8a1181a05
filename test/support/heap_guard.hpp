#pragma once
/// @file
/// HeapGuard: counts every heap allocation and release made while it is alive (RAII).
///
/// In the host-nomalloc preset (IRBNAV_HEAP_GUARD) the test binary links a malloc/calloc/realloc/free
/// interposer (heap_interposer.cpp) that forwards to glibc and counts calls while a guard is armed; every
/// `operator new` ends in malloc (CppUTest's own operator new included), so it is counted too. The guard
/// also turns off Eigen's run-time malloc switch, so an Eigen allocation fails through eigen_assert.
/// Elsewhere (ASan owns malloc there) HeapGuard::available() is false and counts stay 0: the tests that
/// need it are compiled as IGNORE_TEST outside host-nomalloc and show as ignored in the summary.
/// Not thread-safe: arm it on the test's thread only, around the code under test, never around CHECKs.

#include <cstddef>

/// Declares a test that needs the heap guard: a TEST in host-nomalloc, an IGNORE_TEST elsewhere (so it
/// shows as ignored in the summary instead of passing vacuously).
#if defined(IRBNAV_HEAP_GUARD)
#define IRBNAV_HEAP_TEST TEST
#else
#define IRBNAV_HEAP_TEST IGNORE_TEST
#endif

namespace irbnav::test {

class HeapGuard {
 public:
  HeapGuard();
  ~HeapGuard();
  HeapGuard(const HeapGuard&) = delete;
  HeapGuard& operator=(const HeapGuard&) = delete;

  /// Stops counting (idempotent); the destructor calls it.
  void disarm();
  std::size_t allocations() const;  ///< malloc, calloc, realloc, aligned allocations while armed.
  std::size_t releases() const;     ///< free while armed.

  static bool available();

 private:
  bool armed_ = false;
  std::size_t alloc_base_ = 0;
  std::size_t free_base_ = 0;
  std::size_t alloc_end_ = 0;
  std::size_t free_end_ = 0;
};

}  // namespace irbnav::test
