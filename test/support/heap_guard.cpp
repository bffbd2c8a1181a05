#include "heap_guard.hpp"

#include "heap_counters.hpp"

namespace irbnav::test {

HeapGuard::HeapGuard() {
  alloc_base_ = heapAllocationCount();
  free_base_ = heapReleaseCount();
  setHeapCounting(true);
#if defined(EIGEN_RUNTIME_NO_MALLOC)
  Eigen::internal::set_is_malloc_allowed(false);
#endif
  armed_ = true;
}

HeapGuard::~HeapGuard() { disarm(); }

void HeapGuard::disarm() {
  if (!armed_) return;
  setHeapCounting(false);
#if defined(EIGEN_RUNTIME_NO_MALLOC)
  Eigen::internal::set_is_malloc_allowed(true);
#endif
  alloc_end_ = heapAllocationCount();
  free_end_ = heapReleaseCount();
  armed_ = false;
}

std::size_t HeapGuard::allocations() const {
  return (armed_ ? heapAllocationCount() : alloc_end_) - alloc_base_;
}
std::size_t HeapGuard::releases() const { return (armed_ ? heapReleaseCount() : free_end_) - free_base_; }

bool HeapGuard::available() { return heapCountingAvailable(); }

}  // namespace irbnav::test
