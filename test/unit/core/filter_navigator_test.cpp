// The error-state filter's rewind and replay (docs/eskf.md, "Rewind and replay"): late, jittered and out-of-order fixes give the
// on-time run's estimates bit for bit (double and float), split replays the same bits, rejections are
// counted, position-only fixes before the first attitude wait, and whole runs never touch the heap.
#include "irbnav/core/filter_navigator.hpp"

#include <algorithm>

#include "nav_scenario.hpp"

#include "heap_guard.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::FixOutcome;
using irbnav::core::NavStatus;
using irbnav::hal::AbsoluteFix;
using irbnav::hal::DurationUs;
using irbnav::hal::kUsPerS;
using irbnav::test::FilterRig;
using irbnav::test::HeapGuard;
using irbnav::test::Scenario;
using irbnav::test::ScenarioSpec;

namespace {

template <typename S>
bool sameState(const irbnav::core::NavState<S>& a, const irbnav::core::NavState<S>& b) {
  return a.t_us == b.t_us && a.p_n_m == b.p_n_m && a.v_n_mps == b.v_n_mps && a.q_nb.coeffs() == b.q_nb.coeffs();
}

ScenarioSpec noisySpec() {
  ScenarioSpec spec;
  spec.duration_s = 20.0;
  spec.fix_sigma_pos_m = 0.3;
  spec.fix_sigma_att_rad = 0.017;
  return spec;
}

irbnav::core::FilterNavigatorConfig walkConfig() {
  irbnav::core::FilterNavigatorConfig cfg;
  cfg.filter.init_sigma_gyro_bias_radps = 0.05;
  return cfg;
}

/// Runs on time and with `latency`; every fix the late run fused has the on-time run's state and
/// corrections at it, bitwise, and when every fix arrived so has the final estimate and covariance.
template <typename S>
void checkLateEqualsOnTime(Scenario& sc, const std::function<DurationUs(std::size_t)>& latency,
                           const irbnav::core::NavLoopConfig& loop = irbnav::core::NavLoopConfig{},
                           const irbnav::core::FilterNavigatorConfig& cfg = walkConfig()) {
  sc.setLatency([](std::size_t) { return DurationUs{0}; });
  auto on_time = std::make_unique<FilterRig<S>>(cfg);
  on_time->run(sc.samples(), sc.byArrival());
  sc.setLatency(latency);
  auto late = std::make_unique<FilterRig<S>>(cfg, loop);
  late->run(sc.samples(), sc.byArrival());
  CHECK(late->fixes.size() >= 10);
  CHECK(late->fixes.size() <= on_time->fixes.size());
  bool all_equal = true;
  for (std::size_t i = 0; i < late->fixes.size(); ++i) {
    // The late run's fixes are a prefix (by capture time) of the on-time run's, except the newest may
    // still be missing a predecessor in flight: compare the ones whose predecessors all arrived.
    const auto& a = late->fixes.at(i);
    const auto& b = on_time->fixes.at(i);
    if (a.fix.t_meas_us != b.fix.t_meas_us) break;
    all_equal = all_equal && sameState(a.state, b.state) &&
                a.corrections.accel_bias_b_mps2 == b.corrections.accel_bias_b_mps2 &&
                a.corrections.gyro_drift_b_radps == b.corrections.gyro_drift_b_radps && a.flags == b.flags;
  }
  CHECK(all_equal);
  if (late->fixes.size() == on_time->fixes.size() && !late->nav.busy()) {
    CHECK(sameState(on_time->nav.output().state, late->nav.output().state));
    CHECK(on_time->nav.filter().covariance() == late->nav.filter().covariance());
  }
}

}  // namespace

TEST_GROUP(FilterNavigator){};

TEST(FilterNavigator, OnTimeNoisyFixesTrackTheWalk) {
  ScenarioSpec spec = noisySpec();
  spec.duration_s = 40.0;
  Scenario sc(spec);
  auto rig = std::make_unique<FilterRig<double>>(walkConfig());
  rig->run(sc.samples(), sc.byArrival());
  const auto& out = rig->nav.output();
  CHECK(out.status == NavStatus::kTracking);
  CHECK_EQUAL(sc.fixes().size(), rig->nav.diagnostics().fixes_applied);
  double sum2 = 0.0;
  int n = 0;
  for (const auto& o : rig->outputs) {
    if (o.state.t_us < 20 * kUsPerS || !o.position_valid) continue;  // after the biases converged
    sum2 += (o.state.p_n_m - sc.truthAt(o.state.t_us).p_n_m).head<2>().squaredNorm();
    ++n;
  }
  const double rms_2d = std::sqrt(sum2 / n);
  if (std::getenv("IRBNAV_TEST_VERBOSE") != nullptr) std::printf("\n  real-time 2D rms after 20 s: %.3f m", rms_2d);
  CHECK(rms_2d < 0.4);  // measured 0.31 m; the fixes' own 2D error is 0.42 m rms
  CHECK(rig->nav.diagnostics().checkpoints_written >= 39u);
}

TEST(FilterNavigator, LateFixesGiveTheOnTimeEstimatesBitForBit) {
  Scenario sc(noisySpec());
  for (double latency_s : {0.3, 1.0, 2.0, 5.0}) {
    const DurationUs l = irbnav::hal::secondsToDuration(latency_s);
    checkLateEqualsOnTime<double>(sc, [l](std::size_t) { return l; });
  }
}

TEST(FilterNavigator, OutOfOrderFixesGiveTheOnTimeEstimatesBitForBit) {
  Scenario sc(noisySpec());
  // Alternating 2.5 s and 0.7 s: every other fix overtakes its predecessor.
  checkLateEqualsOnTime<double>(sc, [](std::size_t i) { return i % 2 == 0 ? DurationUs{2'500'000} : DurationUs{700'000}; });
  irbnav::core::Pcg32 rng(3);
  std::vector<DurationUs> jitter;
  for (std::size_t i = 0; i < sc.fixes().size(); ++i) jitter.push_back(static_cast<DurationUs>(500'000 + 3e6 * rng.uniform()));
  checkLateEqualsOnTime<double>(sc, [&](std::size_t i) { return jitter[i]; });
}

TEST(FilterNavigator, FloatIsBitIdenticalAcrossLatenciesToo) {
  Scenario sc(noisySpec());
  checkLateEqualsOnTime<float>(sc, [](std::size_t i) { return i % 2 == 0 ? DurationUs{2'500'000} : DurationUs{700'000}; });
}

TEST(FilterNavigator, TooFewCheckpointsForTheLatencyRestartTheFilterAndSaySo) {
  Scenario sc(noisySpec());
  sc.setLatency([](std::size_t) { return DurationUs{3'000'000}; });
  // Two checkpoints cover about 1 s: a fix 3 s late finds none before it and starts the filter over.
  auto small = std::make_unique<FilterRig<double, 2048, 32, 2>>(walkConfig());
  small->run(sc.samples(), sc.byArrival());
  CHECK(small->nav.diagnostics().filter_restarts > 5u);
  auto sized = std::make_unique<FilterRig<double>>(walkConfig());
  sized->run(sc.samples(), sc.byArrival());
  CHECK_EQUAL(0u, sized->nav.diagnostics().filter_restarts);
  CHECK_EQUAL(sized->nav.diagnostics().fixes_applied, small->nav.diagnostics().fixes_applied);
}

TEST(FilterNavigator, SplitReplaysGiveTheSameBits) {
  Scenario sc(noisySpec());
  irbnav::core::NavLoopConfig tight;
  tight.budget_replay_steps = 37;  // a 2 s replay takes six loop steps
  checkLateEqualsOnTime<double>(sc, [](std::size_t) { return DurationUs{2'000'000}; }, tight);
}

TEST(FilterNavigator, PedestrianConstraintsReplayBitForBitToo) {
  // The constraints' state (the learnt speed, the time since the last) lives in the filter, so in every
  // checkpoint.
  Scenario sc(noisySpec());
  irbnav::core::FilterNavigatorConfig cfg = walkConfig();
  cfg.filter.pedestrian.level_walking = true;
  cfg.filter.pedestrian.walking_speed = true;
  cfg.filter.pedestrian.standstill = true;  // with the speed window (a default), its detector's memory too
  cfg.filter.pedestrian.standstill_accel_std_mps2 = 1.0;
  for (auto& m : cfg.filter.pedestrian.by_mode) m.speed_sigma_mps = 0.3f;  // the carrying mode's window too
  checkLateEqualsOnTime<double>(
      sc, [](std::size_t i) { return i % 2 == 0 ? DurationUs{2'500'000} : DurationUs{700'000}; },
      irbnav::core::NavLoopConfig{}, cfg);
}

TEST(FilterNavigator, RejectionsAreCounted) {
  Scenario sc(noisySpec());
  auto rig = std::make_unique<FilterRig<double>>(walkConfig());
  rig->run(sc.samples(), sc.byArrival(), 10 * kUsPerS);
  AbsoluteFix f = sc.fixes()[3];
  CHECK(rig->nav.onFix(f) == FixOutcome::kDuplicate);
  f.t_meas_us = 11 * kUsPerS;
  CHECK(rig->nav.onFix(f) == FixOutcome::kNotYetCovered);
  f.t_meas_us = -5 * kUsPerS;
  CHECK(rig->nav.onFix(f) == FixOutcome::kTooOld);
  const auto& d = rig->nav.diagnostics();
  CHECK_EQUAL(1u, d.fixes_duplicate);
  CHECK_EQUAL(1u, d.fixes_not_covered);
  CHECK_EQUAL(1u, d.fixes_too_old);
  // A fix 30 m off is gated, and counted as such.
  f = sc.fixes()[9];
  f.t_meas_us += 200'000;
  f.p_n_m[0] += 30.0;
  CHECK(rig->nav.onFix(f) == FixOutcome::kApplied);
  CHECK_EQUAL(1u, rig->nav.diagnostics().position_gated);
}

TEST(FilterNavigator, PositionOnlyFixesBeforeTheFirstAttitudeWait) {
  ScenarioSpec spec = noisySpec();
  Scenario sc(spec);
  for (std::size_t i = 0; i < 3; ++i) sc.fixes()[i].has_attitude = false;
  auto rig = std::make_unique<FilterRig<double>>(walkConfig());
  rig->run(sc.samples(), sc.byArrival());
  CHECK_EQUAL(3u, rig->nav.diagnostics().fixes_waiting);
  CHECK(rig->fixes.at(3).flags & irbnav::core::kFilterFixStartedFilter);
  CHECK(rig->nav.output().status == NavStatus::kTracking);
}

namespace {
template <typename S>
void runWithoutHeap() {
  Scenario sc(noisySpec());
  sc.setLatency([](std::size_t i) { return i % 2 == 0 ? DurationUs{2'500'000} : DurationUs{700'000}; });
  const std::vector<AbsoluteFix> arrivals = sc.byArrival();
  auto rig = std::make_unique<FilterRig<S>>(walkConfig());
  HeapGuard guard;
  rig->run(sc.samples(), arrivals, INT64_MAX, /*record=*/false);
  guard.disarm();
  CHECK_EQUAL(0u, guard.allocations());
  CHECK(rig->nav.diagnostics().fixes_out_of_order > 0u);
}
}  // namespace

IRBNAV_HEAP_TEST(FilterNavigator, WholeRunWithReplaysNeverAllocatesDouble) { runWithoutHeap<double>(); }
IRBNAV_HEAP_TEST(FilterNavigator, WholeRunWithReplaysNeverAllocatesFloat) { runWithoutHeap<float>(); }

// Fix dropouts of 10 s and 30 s (a camera covered, no scene recognised): the status says coasting once the
// newest fix is older than coast_after_us, the next fixes bring the estimate back and the status to
// tracking, and the real-time error grows smoothly: with eskf it never rises by more than 5 cm from one
// sample to the next; with eskf-ped's sources it rises by up to about 0.24 m at some of their updates (every
// 250 ms) late in a long dropout, which docs/eskf.md records as a limit.
namespace {

struct DropoutRun {
  double worst_rise_m = 0.0;  // the largest rise of the error between two samples inside a dropout
  double worst_10_m = 0.0, worst_30_m = 0.0, after_m = 0.0;
  bool coasting_in_each = true, tracking_after_each = true;
};

bool inDropout(irbnav::hal::TimeUs t) {
  return (t >= 30 * kUsPerS && t < 40 * kUsPerS) || (t >= 50 * kUsPerS && t < 80 * kUsPerS);
}

DropoutRun runDropouts(bool pedestrian) {
  ScenarioSpec spec = noisySpec();
  spec.duration_s = 100.0;
  Scenario sc(spec);
  std::vector<irbnav::hal::AbsoluteFix>& fixes = sc.fixes();
  fixes.erase(std::remove_if(fixes.begin(), fixes.end(),
                             [](const irbnav::hal::AbsoluteFix& f) { return inDropout(f.t_meas_us); }),
              fixes.end());
  irbnav::core::FilterNavigatorConfig cfg = walkConfig();
  cfg.filter.pedestrian.level_walking = pedestrian;
  cfg.filter.pedestrian.walking_speed = pedestrian;
  cfg.filter.pedestrian.standstill = pedestrian;
  auto rig = std::make_unique<FilterRig<double>>(cfg);
  rig->run(sc.samples(), sc.byArrival());
  DropoutRun r;
  double prev_err = -1.0;
  for (const auto& o : rig->outputs) {
    if (!o.position_valid) continue;
    const irbnav::hal::TimeUs t = o.state.t_us;
    const double err = (o.state.p_n_m - sc.truthAt(t).p_n_m).head<2>().norm();
    if (inDropout(t - kUsPerS / 2) && prev_err >= 0.0) {  // after the last fix before it has been fused
      r.worst_rise_m = std::fmax(r.worst_rise_m, err - prev_err);
      double& worst = t < 45 * kUsPerS ? r.worst_10_m : r.worst_30_m;
      worst = std::fmax(worst, err);
    }
    prev_err = err;
    const bool deep = (t >= 34 * kUsPerS && t < 40 * kUsPerS) || (t >= 54 * kUsPerS && t < 80 * kUsPerS);
    if (deep && o.status != NavStatus::kCoasting) r.coasting_in_each = false;
    const bool back = (t >= 45 * kUsPerS && t < 50 * kUsPerS) || t >= 85 * kUsPerS;
    if (back && o.status != NavStatus::kTracking) r.tracking_after_each = false;
    if (back) r.after_m = std::fmax(r.after_m, err);
  }
  if (std::getenv("IRBNAV_TEST_VERBOSE") != nullptr) {
    std::printf("\n  %s dropouts: worst 2D error %.2f m (10 s), %.2f m (30 s); worst rise %.3f m; after %.2f m",
                pedestrian ? "eskf-ped" : "eskf", r.worst_10_m, r.worst_30_m, r.worst_rise_m, r.after_m);
  }
  return r;
}

}  // namespace

TEST(FilterNavigator, FixDropoutsOf10And30SecondsCoastSmoothlyAndSaySo) {
  for (const bool pedestrian : {false, true}) {
    const DropoutRun r = runDropouts(pedestrian);
    CHECK(r.coasting_in_each);
    CHECK(r.tracking_after_each);
    // 100 Hz at walking speed: about 0.015 m a sample. eskf-ped's walking speed steps the position at some
    // of its 250 ms updates late in the 30 s dropout (docs/eskf.md, "Limits"): 0.45 m with the swinging
    // mode's σ, as which the simulated walk's bounce is detected.
    CHECK(r.worst_rise_m < (pedestrian ? 0.5 : 0.05));
    CHECK(r.worst_10_m < 10.0);
    CHECK(r.worst_30_m < 60.0);
    CHECK(r.after_m < 2.0);  // back within the fixes' reach 5 s after each dropout
  }
}
