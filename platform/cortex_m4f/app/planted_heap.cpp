// Linked only into planted_heap.elf, the image that proves check_image.sh fails when a heap symbol is
// present: one call to malloc, reached from main's loop through a volatile flag.
#include <cstdlib>

extern "C" void* irbnavPlantedAllocation(unsigned n) { return std::malloc(n); }
