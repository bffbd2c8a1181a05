// No heap after initialisation through whole navigator runs with late, out-of-order fixes and replays
// (docs/presets.md, "host-nomalloc"). Meaningful in host-nomalloc (see heap_guard.hpp); ignored elsewhere.
#include "irbnav/core/navigator.hpp"

#include "nav_scenario.hpp"

#include "heap_guard.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::hal::AbsoluteFix;
using irbnav::hal::DurationUs;
using irbnav::test::HeapGuard;
using irbnav::test::NavRig;
using irbnav::test::Scenario;
using irbnav::test::ScenarioSpec;

namespace {

template <typename S>
void runWithoutHeap() {
  ScenarioSpec spec;
  spec.duration_s = 20.0;
  Scenario sc(spec);
  sc.setLatency([](std::size_t i) { return i % 2 == 0 ? DurationUs{2'500'000} : DurationUs{700'000}; });
  const std::vector<AbsoluteFix> arrivals = sc.byArrival();  // made before the guard
  auto rig = std::make_unique<NavRig<S>>();
  HeapGuard guard;
  rig->run(sc.samples(), arrivals, INT64_MAX, /*record=*/false);
  guard.disarm();
  CHECK_EQUAL(0u, guard.allocations());
  CHECK_EQUAL(0u, guard.releases());
  CHECK(rig->nav.diagnostics().fixes_applied >= 18u);
  CHECK(rig->nav.diagnostics().fixes_out_of_order > 0u);
}

}  // namespace

TEST_GROUP(NavigatorHeap){};

IRBNAV_HEAP_TEST(NavigatorHeap, WholeRunWithReplaysNeverAllocatesDouble) { runWithoutHeap<double>(); }
IRBNAV_HEAP_TEST(NavigatorHeap, WholeRunWithReplaysNeverAllocatesFloat) { runWithoutHeap<float>(); }
