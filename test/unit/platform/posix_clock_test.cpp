#include "irbnav/hal/clock.hpp"

#include "CppUTest/TestHarness.h"

TEST_GROUP(PosixClock){};

TEST(PosixClock, NeverDecreases) {
  irbnav::hal::TimeUs last = irbnav::hal::monotonicNow();
  CHECK(last > 0);
  for (int i = 0; i < 10000; ++i) {
    const irbnav::hal::TimeUs now = irbnav::hal::monotonicNow();
    CHECK(now >= last);
    last = now;
  }
}
