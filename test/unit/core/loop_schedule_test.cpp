// The loop's ticks on the caller's clock: due times on the period's grid, lateness and work measured per
// tick, an overrun when the work exceeds the period, missed ticks skipped (counted) instead of a burst.
#include "irbnav/core/loop_schedule.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::LoopSchedule;

TEST_GROUP(LoopSchedule){};

TEST(LoopSchedule, TicksAreDueOnThePeriodsGridFromTheStart) {
  LoopSchedule s(10'000);
  s.start(5'000);
  CHECK_FALSE(s.due(4'999));
  CHECK_EQUAL(1, s.untilNextUs(4'999));
  CHECK_TRUE(s.due(5'000));
  CHECK_EQUAL(0, s.untilNextUs(5'000));
  CHECK_EQUAL(300, s.beginTick(5'300));
  CHECK_EQUAL(700, s.endTick(6'000));
  CHECK_EQUAL(15'000, s.nextTickUs());  // the grid, not the start plus a period
  CHECK_EQUAL(9'000, s.untilNextUs(6'000));
  CHECK_EQUAL(100, s.beginTick(15'100));
  s.endTick(15'200);
  CHECK_EQUAL(25'000, s.nextTickUs());
  const auto& d = s.diagnostics();
  CHECK_EQUAL(2u, d.ticks);
  CHECK_EQUAL(300, d.worst_lateness_us);
  CHECK_EQUAL(700, d.worst_work_us);
  CHECK_EQUAL(0u, d.overruns);
  CHECK_EQUAL(0u, d.skipped_ticks);
}

TEST(LoopSchedule, WorkOverThePeriodIsAnOverrunAndTheMissedTicksAreSkippedNotBurst) {
  LoopSchedule s(10'000);
  s.start(0);
  s.beginTick(0);
  s.endTick(10'000);  // exactly the period: no overrun, the next tick (10 ms) is due now
  CHECK_EQUAL(0u, s.diagnostics().overruns);
  CHECK_EQUAL(10'000, s.nextTickUs());
  CHECK_EQUAL(0u, s.diagnostics().skipped_ticks);
  s.beginTick(10'000);
  CHECK_EQUAL(25'001, s.endTick(35'001));  // 20, 30 ms passed without a tick
  CHECK_EQUAL(1u, s.diagnostics().overruns);
  CHECK_EQUAL(2u, s.diagnostics().skipped_ticks);
  CHECK_EQUAL(40'000, s.nextTickUs());
  s.beginTick(40'000);
  s.endTick(40'010);
  CHECK_EQUAL(50'000, s.nextTickUs());
  CHECK_EQUAL(3u, s.diagnostics().ticks);
  CHECK_EQUAL(1u, s.diagnostics().overruns);
}

TEST(LoopSchedule, ALateStartIsLatenessNotASkipAndRestartingClearsTheAccount) {
  LoopSchedule s(1'000);
  s.start(0);
  CHECK_EQUAL(2'500, s.beginTick(2'500));  // begun 2.5 periods late: the tick is the one due at 0
  s.endTick(2'600);
  CHECK_EQUAL(3'000, s.nextTickUs());  // 1 and 2 ms passed while it ran late
  CHECK_EQUAL(2u, s.diagnostics().skipped_ticks);
  CHECK_EQUAL(2'500, s.diagnostics().worst_lateness_us);
  s.start(100'000);
  CHECK_EQUAL(100'000, s.nextTickUs());
  CHECK_EQUAL(0u, s.diagnostics().ticks);
  CHECK_EQUAL(0u, s.diagnostics().skipped_ticks);
  CHECK_EQUAL(0, s.diagnostics().worst_lateness_us);
}

TEST(LoopSchedule, ANonPositivePeriodIsOneMicrosecond) {
  LoopSchedule s(0);
  CHECK_EQUAL(1, s.periodUs());
  s.start(0);
  s.beginTick(0);
  s.endTick(0);
  CHECK_EQUAL(1, s.nextTickUs());
}
