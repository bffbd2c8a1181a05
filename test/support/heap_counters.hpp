#pragma once
// Link-time seam between HeapGuard and the allocator: heap_interposer.cpp (host-nomalloc) or
// heap_counters_off.cpp (every other preset) defines these.
#include <cstddef>

namespace irbnav::test {
void setHeapCounting(bool on);
std::size_t heapAllocationCount();
std::size_t heapReleaseCount();
bool heapCountingAvailable();
}  // namespace irbnav::test
