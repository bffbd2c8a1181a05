// The timed loop's own bookkeeping: fixes delivered only once their arrival time has passed, the wall
// time the caller reports against the budget, and a clock that goes backwards.
#include "irbnav/core/nav_loop.hpp"

#include "nav_scenario.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::hal::AbsoluteFix;
using irbnav::test::NavRig;
using irbnav::test::Scenario;
using irbnav::test::ScenarioSpec;

TEST_GROUP(NavLoop){};

TEST(NavLoop, DeliversAFixOnlyOnceItsArrivalTimeHasPassed) {
  ScenarioSpec spec;
  spec.duration_s = 3.0;
  Scenario sc(spec);
  NavRig<double> rig;
  for (std::size_t k = 0; k <= 100; ++k) rig.nav.onImu(sc.samples()[k]);  // up to 1.0 s
  AbsoluteFix f = sc.fixes()[0];  // captured at 0.5 s
  f.t_rx_us = 1'700'000;
  rig.queue.push(f);
  rig.loop.step(1'000'000);
  CHECK_EQUAL(1u, rig.queue.size());  // not yet arrived on the loop's clock
  CHECK_EQUAL(0u, rig.loop.diagnostics().fixes_delivered);
  rig.loop.step(1'700'000);
  CHECK_EQUAL(0u, rig.queue.size());
  CHECK_EQUAL(1u, rig.loop.diagnostics().fixes_delivered);
  CHECK_EQUAL(1u, rig.nav.diagnostics().fixes_applied);
}

TEST(NavLoop, ReportedWallTimeIsCheckedAgainstTheBudget) {
  NavRig<double> rig(irbnav::core::NavigatorConfig{}, irbnav::core::NavLoopConfig{10'000, 2'000, 100, 8});
  rig.loop.recordStepDuration(1'500);
  CHECK_EQUAL(0u, rig.loop.diagnostics().overruns);
  rig.loop.recordStepDuration(2'500);
  rig.loop.recordStepDuration(1'800);
  CHECK_EQUAL(1u, rig.loop.diagnostics().overruns);
  CHECK_EQUAL(2'500, rig.loop.diagnostics().worst_step_us);
}

TEST(NavLoop, AClockGoingBackwardsIsCountedAndIgnored) {
  NavRig<double> rig;
  rig.loop.step(5'000'000);
  CHECK_EQUAL(0u, rig.loop.step(4'000'000));
  CHECK_EQUAL(1u, rig.loop.diagnostics().clock_backwards);
  CHECK_EQUAL(1u, rig.loop.diagnostics().steps);
  CHECK_EQUAL(5'000'000, rig.loop.diagnostics().last_now_us);
}
