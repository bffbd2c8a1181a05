// hal::monotonicNow() for POSIX: CLOCK_MONOTONIC (never steps with wall-clock changes).
#include <time.h>

#include "irbnav/hal/clock.hpp"

namespace irbnav::hal {

TimeUs monotonicNow() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<TimeUs>(ts.tv_sec) * kUsPerS + static_cast<TimeUs>(ts.tv_nsec / 1000);
}

}  // namespace irbnav::hal
