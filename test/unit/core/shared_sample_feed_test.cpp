// One sample history for both navigators (shared_sample_feed.hpp, the Cortex-M4F composition): with late
// and overtaking fixes, each navigator on the shared history gives, sample by sample, the bits it gives on
// a private history (double and float); the feed refuses bad samples once for all; a navigator wired to
// another history refuses the record and counts it; the shared run never touches the heap.
#include "irbnav/core/shared_sample_feed.hpp"

#include <limits>
#include <memory>

#include "heap_guard.hpp"
#include "nav_scenario.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::FilterNavigator;
using irbnav::core::Navigator;
using irbnav::hal::DurationUs;
using irbnav::hal::ImuSample;
using irbnav::hal::Status;
using irbnav::test::FilterRig;
using irbnav::test::HeapGuard;
using irbnav::test::NavRig;
using irbnav::test::Scenario;
using irbnav::test::ScenarioSpec;

namespace {

/// Both navigators on one history, each with its own fixes, queue and loop (as on the firmware image).
template <typename S, std::size_t NSamples = 2048>
struct SharedRig {
  irbnav::core::SampleHistory<S, NSamples> samples;
  irbnav::core::SharedSampleFeed<S> feed{samples};
  irbnav::core::FixHistory<S, 32> nav_fixes;
  irbnav::core::FixHistory<S, 32> filter_fixes;
  irbnav::core::CheckpointHistory<S, 32> checkpoints;
  irbnav::core::FixQueue<16> nav_queue;
  irbnav::core::FixQueue<16> filter_queue;
  Navigator<S> nav{irbnav::core::NavigatorConfig{}, samples, nav_fixes};
  FilterNavigator<S> filter{irbnav::core::FilterNavigatorConfig{}, samples, filter_fixes, checkpoints};
  irbnav::core::NavLoop<S> nav_loop{nav, nav_queue, irbnav::core::NavLoopConfig{}};
  irbnav::core::NavLoop<S, FilterNavigator<S>> filter_loop{filter, filter_queue, irbnav::core::NavLoopConfig{}};
  std::vector<irbnav::core::NavOutput<S>> nav_outputs;
  std::vector<irbnav::core::NavOutput<S>> filter_outputs;

  SharedRig() {
    nav_queue.setHorizon(DurationUs{8} * irbnav::hal::kUsPerS);
    filter_queue.setHorizon(DurationUs{8} * irbnav::hal::kUsPerS);
  }

  void run(const std::vector<ImuSample>& imu, const std::vector<irbnav::hal::AbsoluteFix>& by_arrival,
           bool record = true) {
    std::size_t next_fix = 0;
    for (const ImuSample& s : imu) {
      feed.onImu(s, nav, filter);
      while (next_fix < by_arrival.size() && by_arrival[next_fix].t_rx_us <= s.t_meas_us) {
        nav_queue.push(by_arrival[next_fix]);
        filter_queue.push(by_arrival[next_fix++]);
      }
      nav_loop.step(s.t_meas_us);
      filter_loop.step(s.t_meas_us);
      if (record) {
        nav_outputs.push_back(nav.output());
        filter_outputs.push_back(filter.output());
      }
    }
  }
};

template <typename S>
bool sameOutputs(const std::vector<irbnav::core::NavOutput<S>>& a, const std::vector<irbnav::core::NavOutput<S>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto& x = a[k].state;
    const auto& y = b[k].state;
    if (x.t_us != y.t_us || x.p_n_m != y.p_n_m || x.v_n_mps != y.v_n_mps || x.q_nb.coeffs() != y.q_nb.coeffs() ||
        a[k].status != b[k].status || a[k].replay_pending != b[k].replay_pending) {
      return false;
    }
  }
  return true;
}

Scenario lateScenario() {
  ScenarioSpec spec;
  spec.duration_s = 15.0;
  spec.fix_sigma_pos_m = 0.3;
  spec.fix_sigma_att_rad = 0.017;
  Scenario sc(spec);
  // Alternating 2.5 s and 0.7 s: fixes overtake each other.
  sc.setLatency([](std::size_t i) { return i % 2 == 0 ? DurationUs{2'500'000} : DurationUs{700'000}; });
  return sc;
}

template <typename S>
void checkSharedEqualsPrivate() {
  Scenario sc = lateScenario();
  const auto fixes = sc.byArrival();
  auto shared = std::make_unique<SharedRig<S>>();
  shared->run(sc.samples(), fixes);
  auto own_nav = std::make_unique<NavRig<S>>();
  own_nav->run(sc.samples(), fixes);
  auto own_filter = std::make_unique<FilterRig<S>>();
  own_filter->run(sc.samples(), fixes);
  CHECK_EQUAL(sc.samples().size(), shared->nav_outputs.size());
  CHECK(sameOutputs(own_nav->outputs, shared->nav_outputs));
  CHECK(sameOutputs(own_filter->outputs, shared->filter_outputs));
  CHECK(shared->filter.filter().covariance() == own_filter->nav.filter().covariance());
  CHECK_EQUAL(sc.samples().size(), shared->feed.diagnostics().imu_recorded);
  CHECK_EQUAL(sc.samples().size(), shared->nav.diagnostics().imu_samples);
  CHECK_EQUAL(sc.samples().size(), shared->filter.diagnostics().imu_samples);
  CHECK(shared->nav.diagnostics().fixes_applied >= 12);
  CHECK_EQUAL(own_nav->nav.diagnostics().fixes_applied, shared->nav.diagnostics().fixes_applied);
  CHECK_EQUAL(own_filter->nav.diagnostics().fixes_applied, shared->filter.diagnostics().fixes_applied);
  CHECK(shared->nav.diagnostics().fixes_out_of_order > 0);
}

}  // namespace

TEST_GROUP(SharedSampleFeed){};

TEST(SharedSampleFeed, BothNavigatorsGiveTheBitsOfPrivateHistoriesDouble) { checkSharedEqualsPrivate<double>(); }
TEST(SharedSampleFeed, BothNavigatorsGiveTheBitsOfPrivateHistoriesFloat) { checkSharedEqualsPrivate<float>(); }

TEST(SharedSampleFeed, RefusedSamplesReachNoNavigator) {
  auto rig = std::make_unique<SharedRig<double>>();
  Scenario sc = lateScenario();
  ImuSample s = sc.samples()[0];
  CHECK(Status::kOk == rig->feed.onImu(s, rig->nav, rig->filter));
  CHECK(Status::kTimeNotIncreasing == rig->feed.onImu(s, rig->nav, rig->filter));  // same time again
  ImuSample bad = sc.samples()[1];
  bad.f_b_mps2[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK(Status::kInvalidSample == rig->feed.onImu(bad, rig->nav, rig->filter));
  CHECK_EQUAL(1u, rig->samples.size());
  CHECK_EQUAL(1u, rig->feed.diagnostics().imu_recorded);
  CHECK_EQUAL(2u, rig->feed.diagnostics().imu_rejected);
  CHECK_EQUAL(1u, rig->nav.diagnostics().imu_samples);
  CHECK_EQUAL(1u, rig->filter.diagnostics().imu_samples);
  CHECK_EQUAL(0u, rig->nav.diagnostics().imu_rejected);
}

TEST(SharedSampleFeed, ANavigatorOnAnotherHistoryRefusesTheRecord) {
  auto rig = std::make_unique<SharedRig<double>>();
  auto other = std::make_unique<NavRig<double>>();  // its navigator records into its own history
  auto other_filter = std::make_unique<FilterRig<double>>();
  Scenario sc = lateScenario();
  CHECK(Status::kInvalidSample == rig->feed.onImu(sc.samples()[0], rig->nav, other->nav, other_filter->nav));
  CHECK_EQUAL(1u, rig->nav.diagnostics().imu_samples);
  CHECK_EQUAL(0u, other->nav.diagnostics().imu_samples);
  CHECK_EQUAL(1u, other->nav.diagnostics().imu_rejected);
  CHECK_EQUAL(1u, other_filter->nav.diagnostics().imu_rejected);
  CHECK_EQUAL(0u, other->samples.size());
}

IRBNAV_HEAP_TEST(SharedSampleFeed, ASharedRunWithReplaysNeverAllocates) {
  Scenario sc = lateScenario();
  const auto fixes = sc.byArrival();
  auto rig = std::make_unique<SharedRig<float>>();
  HeapGuard guard;
  rig->run(sc.samples(), fixes, false);
  guard.disarm();
  CHECK_EQUAL(0u, guard.allocations());
  CHECK(rig->filter.diagnostics().replay_steps_total > 0);
  CHECK(rig->nav.diagnostics().replay_steps_total > 0);
}
