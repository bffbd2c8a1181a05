// The time base's conversions: a time kept as its low 32 bits widens back to itself within 2^31 µs either
// side of now, across the 32-bit wrap and for negative times.
#include "irbnav/hal/time.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::hal::TimeUs;
using irbnav::hal::timeLow32Us;
using irbnav::hal::widenTimeLow32Us;

TEST_GROUP(Time){};

TEST(Time, ATimesLow32BitsWidenBackToItWithin35MinutesEitherSideOfNow) {
  constexpr TimeUs kHalf = TimeUs{1} << 31;
  const TimeUs times[] = {0, 1'000'000, 2 * kHalf - 1, 2 * kHalf, 2 * kHalf + 5, 7 * 2 * kHalf + 123'456, -1,
                          -2 * kHalf - 9, (TimeUs{1} << 52) - 1};
  // The stamp before now (the usual case), and after it: an interrupt's clock read a millisecond ahead of the
  // loop's, across the 32-bit wrap too.
  const TimeUs offsets[] = {0, 1, 10'000, kHalf - 1, -1, -1'000, -(kHalf - 1)};
  for (const TimeUs t : times) {
    for (const TimeUs d : offsets) CHECK_EQUAL(t, widenTimeLow32Us(timeLow32Us(t), t + d));
  }
  // 2^31 µs or more away, it is taken for the nearest time with those bits.
  CHECK_EQUAL(5 - 2 * kHalf, widenTimeLow32Us(timeLow32Us(5), 5 - kHalf - 1));
  CHECK_EQUAL(5 + 2 * kHalf, widenTimeLow32Us(timeLow32Us(5), 5 + kHalf + 1));
}
