// The time base's conversions: a time kept as its low 32 bits widens back to itself within 2^32 µs of now,
// across the 32-bit wrap and for negative times.
#include "irbnav/hal/time.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::hal::TimeUs;
using irbnav::hal::timeLow32Us;
using irbnav::hal::widenTimeLow32Us;

TEST_GROUP(Time){};

TEST(Time, ATimesLow32BitsWidenBackToItWithin71MinutesBeforeNow) {
  constexpr TimeUs kWrap = TimeUs{1} << 32;
  const TimeUs times[] = {0, 1'000'000, kWrap - 1, kWrap, kWrap + 5, 7 * kWrap + 123'456, -1, -kWrap - 9,
                          (TimeUs{1} << 52) - 1};
  const TimeUs ages[] = {0, 1, 10'000, kWrap / 2, kWrap - 1};
  for (const TimeUs t : times) {
    for (const TimeUs age : ages) CHECK_EQUAL(t, widenTimeLow32Us(timeLow32Us(t), t + age));
  }
  // 2^32 µs or more before now, it is taken for the latest time with those bits: one wrap later.
  CHECK_EQUAL(5 + kWrap, widenTimeLow32Us(timeLow32Us(5), 5 + kWrap));
  CHECK_EQUAL(5 + kWrap, widenTimeLow32Us(timeLow32Us(5), 5 + kWrap + 1));
}
