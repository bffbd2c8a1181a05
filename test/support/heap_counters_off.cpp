// Presets without the interposer (ASan replaces malloc itself): nothing is counted.
#include "heap_counters.hpp"

namespace irbnav::test {
void setHeapCounting(bool) {}
std::size_t heapAllocationCount() { return 0; }
std::size_t heapReleaseCount() { return 0; }
bool heapCountingAvailable() { return false; }
}  // namespace irbnav::test
