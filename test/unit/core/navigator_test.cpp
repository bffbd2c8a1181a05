// The navigator's required properties (docs/navigator.md). Figures measured when written are in
// docs/navigator.md; IRBNAV_TEST_VERBOSE=1 prints them.
#include "irbnav/core/navigator.hpp"

#include "nav_scenario.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::FixOutcome;
using irbnav::core::NavOutput;
using irbnav::core::NavStatus;
using irbnav::hal::AbsoluteFix;
using irbnav::hal::DurationUs;
using irbnav::hal::kUsPerS;
using irbnav::test::NavRig;
using irbnav::test::Scenario;
using irbnav::test::ScenarioSpec;

namespace {

bool verbose() { return std::getenv("IRBNAV_TEST_VERBOSE") != nullptr; }

template <typename S>
bool sameState(const irbnav::core::NavState<S>& a, const irbnav::core::NavState<S>& b) {
  // Bitwise: the property is "identical", not "close".
  return a.t_us == b.t_us && a.p_n_m == b.p_n_m && a.v_n_mps == b.v_n_mps && a.q_nb.coeffs() == b.q_nb.coeffs();
}

/// Runs the scenario with the given latency pattern and checks the late run's trajectory (as it knows it
/// at the end) against the on-time run's real-time output, sample by sample, bitwise.
template <typename S>
std::size_t checkLateEqualsOnTime(Scenario& sc, const std::function<DurationUs(std::size_t)>& latency) {
  sc.setLatency([](std::size_t) { return DurationUs{0}; });
  NavRig<S> on_time;
  on_time.run(sc.samples(), sc.byArrival());
  sc.setLatency(latency);
  NavRig<S> late;
  late.run(sc.samples(), sc.byArrival());
  // The last fix may still be in flight at the end of the data: the comparison stops at the last fix
  // both runs have applied.
  std::size_t in_flight = 0;  // arrive after the end of the data
  for (const AbsoluteFix& f : sc.fixes()) in_flight += f.t_rx_us > sc.samples().back().t_meas_us ? 1 : 0;
  CHECK_EQUAL(on_time.nav.diagnostics().fixes_applied,
              late.nav.diagnostics().fixes_applied + late.queue.size() + in_flight);
  const irbnav::hal::TimeUs t_from = late.samples.oldestTimeUs();
  std::size_t k = 0;
  while (k < on_time.outputs.size() && on_time.outputs[k].state.t_us < t_from) ++k;
  std::size_t compared = 0;
  bool all_equal = true;
  // Compare up to the first capture time the late run has not applied yet (still in flight or queued).
  irbnav::hal::TimeUs t_limit = INT64_MAX;
  for (const AbsoluteFix& f : sc.fixes()) {
    bool applied = false;
    for (std::size_t i = 0; i < late.fixes.size(); ++i) applied = applied || late.fixes.at(i).fix.t_meas_us == f.t_meas_us;
    if (!applied && f.t_meas_us >= t_from) t_limit = std::min(t_limit, f.t_meas_us);
  }
  late.nav.replayTrajectory(t_from, [&](const irbnav::core::NavState<S>& s, NavStatus) {
    while (k < on_time.outputs.size() && on_time.outputs[k].state.t_us < s.t_us) ++k;
    if (k >= on_time.outputs.size() || s.t_us >= t_limit) return;
    if (on_time.outputs[k].state.t_us == s.t_us && on_time.outputs[k].position_valid) {
      const bool eq = sameState(on_time.outputs[k].state, s);
      if (!eq && all_equal && verbose()) {
        std::printf("\n  first mismatch at t = %lld us: |dp| = %.3e m, |dv| = %.3e",
                    static_cast<long long>(s.t_us), (on_time.outputs[k].state.p_n_m - s.p_n_m).norm(),
                    (on_time.outputs[k].state.v_n_mps - s.v_n_mps).norm());
      }
      all_equal = all_equal && eq;
      ++compared;
    }
  });
  CHECK(all_equal);
  if (late.queue.size() == 0 && in_flight == 0) CHECK(sameState(on_time.nav.output().state, late.nav.output().state));
  return compared;
}

// A 16 s scenario run twice: `on_time` with every fix on time, then `late` (with its own loop budget) with
// the fixes' latencies given by `latency`.
template <typename Latency>
void runOnTimeThenLate(NavRig<double>& on_time, NavRig<double>& late, Latency latency) {
  ScenarioSpec spec;
  spec.duration_s = 16.0;
  Scenario sc(spec);
  sc.setLatency([](std::size_t) { return DurationUs{0}; });
  on_time.run(sc.samples(), sc.byArrival());
  sc.setLatency(latency);
  late.run(sc.samples(), sc.byArrival());
}

// The trajectory `late` knows now, from its oldest sample to before t_end_us, against the on-time run's
// real-time outputs: the samples compared, or 0 if one differs in a bit (the first difference printed).
std::size_t samplesAsOnTime(const NavRig<double>& on_time, const NavRig<double>& late, irbnav::hal::TimeUs t_end_us) {
  std::size_t k = 0;
  std::size_t compared = 0;
  bool equal = true;
  late.nav.replayTrajectory(late.samples.oldestTimeUs(), [&](const irbnav::core::NavState<double>& s, NavStatus) {
    while (k < on_time.outputs.size() && on_time.outputs[k].state.t_us < s.t_us) ++k;
    if (k < on_time.outputs.size() && on_time.outputs[k].state.t_us == s.t_us && s.t_us < t_end_us) {
      const bool eq = sameState(on_time.outputs[k].state, s);
      if (!eq && equal && verbose()) {
        std::printf("\n  first mismatch at %lld us, |dp| %.3e", static_cast<long long>(s.t_us),
                    (on_time.outputs[k].state.p_n_m - s.p_n_m).norm());
      }
      equal = equal && eq;
      ++compared;
    }
  });
  return equal ? compared : 0;
}

}  // namespace

TEST_GROUP(Navigator){};

TEST(Navigator, OnTimeFixesRecoverBiasAndDrift) {
  ScenarioSpec spec;
  spec.duration_s = 20.0;
  Scenario sc(spec);
  NavRig<double> rig;
  rig.run(sc.samples(), sc.byArrival());
  const auto& out = rig.nav.output();
  const Eigen::Vector3d bias_err = out.corrections.accel_bias_b_mps2 - spec.accel_bias_b_mps2;
  const Eigen::Vector3d drift_err = out.corrections.gyro_drift_b_radps - spec.gyro_drift_b_radps;
  const double pos_err = (out.state.p_n_m - sc.truthAt(out.state.t_us).p_n_m).norm();
  if (verbose()) {
    std::printf("\n  on time, 1 s: bias err %.3e m/s², drift err %.3e rad/s, pos err %.3e m, cond %.1f",
                bias_err.norm(), drift_err.norm(), pos_err, rig.fixes.at(rig.fixes.size() - 1).condition);
  }
  CHECK(out.status == NavStatus::kTracking);
  CHECK_EQUAL(sc.fixes().size(), rig.nav.diagnostics().fixes_applied);
  CHECK(bias_err.norm() < 1e-4);   // measured 3.0e-5 m/s² (truth 0.1 m/s²)
  CHECK(drift_err.norm() < 5e-6);  // measured 1.1e-6 rad/s (truth 0.027 rad/s)
  CHECK(pos_err < 1e-4);           // measured 3.1e-6 m at the end
  // The real-time output over the whole run, once tracking: the largest 2D error between fixes.
  double worst_2d = 0.0;
  for (const auto& o : rig.outputs) {
    if (o.status != NavStatus::kTracking || o.state.t_us < 3 * kUsPerS) continue;
    worst_2d = std::max(worst_2d, (o.state.p_n_m - sc.truthAt(o.state.t_us).p_n_m).head<2>().norm());
  }
  if (verbose()) std::printf("\n  on time, 1 s: worst real-time 2D error after 3 s: %.3e m", worst_2d);
  CHECK(worst_2d < 2e-3);
  CHECK_EQUAL(0u, rig.nav.diagnostics().ill_conditioned);
}

TEST(Navigator, LateFixesGiveTheOnTimeTrajectoryBitForBit) {
  ScenarioSpec spec;
  spec.duration_s = 16.0;
  Scenario sc(spec);
  for (double latency_s : {0.0, 1.0, 2.0, 5.0}) {
    const DurationUs l = irbnav::hal::secondsToDuration(latency_s);
    const std::size_t n = checkLateEqualsOnTime<double>(sc, [l](std::size_t) { return l; });
    if (verbose()) std::printf("\n  latency %.0f s: %zu samples compared bitwise", latency_s, n);
    CHECK(n > 500);
  }
}

TEST(Navigator, OutOfOrderAndJitteredFixesGiveTheOnTimeTrajectory) {
  ScenarioSpec spec;
  spec.duration_s = 16.0;
  Scenario sc(spec);
  // Even fixes 2.5 s late, odd ones 0.7 s: every odd fix overtakes the even one before it.
  std::size_t n = checkLateEqualsOnTime<double>(sc, [](std::size_t i) {
    return i % 2 == 0 ? DurationUs{2'500'000} : DurationUs{700'000};
  });
  CHECK(n > 500);
  // Random latencies between 0.5 and 4.5 s (fixed seed), arriving in any order.
  std::mt19937 rng(7);
  std::uniform_int_distribution<DurationUs> lat(500'000, 4'500'000);
  std::vector<DurationUs> lats(sc.fixes().size());
  for (auto& x : lats) x = lat(rng);
  n = checkLateEqualsOnTime<double>(sc, [&](std::size_t i) { return lats[i]; });
  CHECK(n > 500);
  // And the out-of-order counter saw it.
  NavRig<double> rig;
  rig.run(sc.samples(), sc.byArrival());
  CHECK(rig.nav.diagnostics().fixes_out_of_order > 0);
}

TEST(Navigator, FloatRunsAreBitIdenticalToo) {
  ScenarioSpec spec;
  spec.duration_s = 12.0;
  Scenario sc(spec);
  const std::size_t n = checkLateEqualsOnTime<float>(sc, [](std::size_t i) {
    return i % 3 == 0 ? DurationUs{3'000'000} : DurationUs{1'200'000};
  });
  CHECK(n > 400);
}

TEST(Navigator, RealTimeOutputUsesOnlyTheFixesArrivedByThen) {
  ScenarioSpec spec;
  spec.duration_s = 14.0;
  Scenario sc(spec);
  sc.setLatency([](std::size_t i) { return DurationUs{1'500'000 + 400'000 * static_cast<DurationUs>(i % 4)}; });
  const std::vector<AbsoluteFix> arrivals = sc.byArrival();
  NavRig<double> late;
  late.run(sc.samples(), arrivals);
  for (std::size_t k : {std::size_t{250}, std::size_t{601}, std::size_t{877}, std::size_t{1203}}) {
    const irbnav::hal::TimeUs t = sc.samples()[k].t_meas_us;
    // A run that is only ever given the fixes that had arrived by t, all on time.
    std::vector<AbsoluteFix> known;
    for (const AbsoluteFix& f : arrivals) {
      if (f.t_rx_us <= t) {
        AbsoluteFix g = f;
        g.t_rx_us = g.t_meas_us;
        known.push_back(g);
      }
    }
    NavRig<double> oracle;
    oracle.run(sc.samples(), known, t);
    CHECK(sameState(oracle.nav.output().state, late.outputs[k].state));
    CHECK_EQUAL(oracle.nav.diagnostics().fixes_applied, late.outputs.size() > k ? oracle.nav.diagnostics().fixes_applied : 0u);
  }
}

TEST(Navigator, TooOldFixesAreCountedAndDropped) {
  ScenarioSpec spec;
  spec.duration_s = 12.0;
  Scenario sc(spec);
  // History of 400 samples (4 s): a fix 6 s late finds its capture time gone.
  sc.setLatency([](std::size_t i) { return i == 5 ? DurationUs{6'000'000} : DurationUs{200'000}; });
  NavRig<double, 400> rig;
  rig.run(sc.samples(), sc.byArrival());
  CHECK_EQUAL(1u, rig.nav.diagnostics().fixes_too_old);
  CHECK_EQUAL(sc.fixes().size() - 1, rig.nav.diagnostics().fixes_applied);
  CHECK_EQUAL(0u, rig.queue.size());
}

TEST(Navigator, QueueOverflowAndDuplicatesAreCounted) {
  ScenarioSpec spec;
  spec.duration_s = 12.0;
  spec.fix_interval_s = 0.5;
  Scenario sc(spec);
  // Everything arrives at once at 11.9 s. The queue's horizon (8 s) refuses the 7 fixes captured before
  // 3.9 s as too old; a queue of 4 takes 4 of the other 16 and counts 12 as queue-full.
  sc.setLatency([&](std::size_t i) { return DurationUs{11'900'000} - sc.fixes()[i].t_meas_us; });
  NavRig<double, 2048, 32, 4> rig;
  rig.run(sc.samples(), sc.byArrival());
  CHECK_EQUAL(23u, sc.fixes().size());
  CHECK_EQUAL(7u, rig.queue.count(irbnav::core::FixVerdict::kTooOld));
  CHECK_EQUAL(4u, rig.queue.count(irbnav::core::FixVerdict::kAccepted));
  CHECK_EQUAL(12u, rig.queue.count(irbnav::core::FixVerdict::kQueueFull));
  CHECK_EQUAL(19u, rig.queue.rejected());
  CHECK_EQUAL(4u, rig.nav.diagnostics().fixes_applied);
  // A duplicate capture time is refused by the navigator as well as by the queue.
  const AbsoluteFix again = rig.fixes.at(rig.fixes.size() - 1).fix;
  CHECK(rig.nav.onFix(again) == FixOutcome::kDuplicate);
  CHECK_EQUAL(1u, rig.nav.diagnostics().fixes_duplicate);
}

TEST(Navigator, StatusGoesInitialisingTrackingCoasting) {
  ScenarioSpec spec;
  spec.duration_s = 10.0;
  Scenario sc(spec);
  std::vector<AbsoluteFix> fixes = sc.byArrival();
  fixes.resize(4);  // fixes at 0.5, 1.5, 2.5, 3.5 s, then none
  NavRig<double> rig;
  rig.run(sc.samples(), fixes);
  auto at = [&](double t_s) -> const NavOutput<double>& {
    return rig.outputs[static_cast<std::size_t>(t_s * 100.0)];
  };
  CHECK(at(0.3).status == NavStatus::kInitialising);
  CHECK(!at(0.3).position_valid);
  CHECK(at(1.0).status == NavStatus::kInitialising);  // one fix: no velocity yet
  CHECK(at(2.0).status == NavStatus::kTracking);
  CHECK(at(2.0).position_valid);
  CHECK(at(8.0).status == NavStatus::kCoasting);      // > 3 s since the last fix
  CHECK_EQUAL(irbnav::hal::secondsToDuration(8.0 - 3.5), at(8.0).fix_age_us);
}

TEST(Navigator, FixNotYetCoveredWaitsInTheQueue) {
  ScenarioSpec spec;
  spec.duration_s = 5.0;
  Scenario sc(spec);
  std::vector<AbsoluteFix> fixes = sc.byArrival();
  NavRig<double> rig;
  // The fix at 0.5 s is handed over before any sample covers it.
  rig.queue.push(fixes[0]);
  rig.loop.step(fixes[0].t_rx_us);
  CHECK_EQUAL(1u, rig.queue.size());
  CHECK_EQUAL(1u, rig.nav.diagnostics().fixes_not_covered);
  std::vector<AbsoluteFix> rest(fixes.begin() + 1, fixes.end());
  rig.run(sc.samples(), rest);
  CHECK_EQUAL(0u, rig.queue.size());
  CHECK_EQUAL(fixes.size(), rig.nav.diagnostics().fixes_applied);
}

TEST(Navigator, PositionOnlyFixesWithDriftOff) {
  // The paper's position-only mode (a total station, GPS): after an initial attitude (the first fix's;
  // on the rig the device AHRS), no attitude reset and no drift estimate; the bias is still estimated
  // from the positions.
  ScenarioSpec spec;
  spec.duration_s = 12.0;
  spec.gyro_drift_b_radps = Eigen::Vector3d::Zero();
  spec.motion = irbnav::core::SyntheticMotion::circle(5.0, 1.0);
  Scenario sc(spec);
  for (std::size_t i = 1; i < sc.fixes().size(); ++i) sc.fixes()[i].has_attitude = false;
  irbnav::core::NavigatorConfig cfg;
  cfg.drift = irbnav::core::DriftMode::kOff;
  NavRig<double> rig(cfg);
  rig.run(sc.samples(), sc.byArrival());
  const auto& out = rig.nav.output();
  const double bias_err = (out.corrections.accel_bias_b_mps2 - spec.accel_bias_b_mps2).norm();
  if (verbose()) std::printf("\n  position-only circle: bias err %.3e", bias_err);
  CHECK(bias_err < 1e-3);
  CHECK(out.corrections.gyro_drift_b_radps.isZero(0.0));
}

TEST(Navigator, IllConditionedSystemsKeepTheBias) {
  // A fix 2 ms after the one before it degrades the 6×6 system (T1 → 0, B1 ~ T1²: condition ~1e3
  // against ~10 for 1 s spacing). With a threshold below that, the solve is refused, the previous bias
  // kept, the velocity taken by least squares, and it is counted. (The system is singular only when
  // T2·B1 = T1·B2; constant attitude gives T2·B1 - T1·B2 = C T1 T2 (T1 - T2)/2, never zero.)
  ScenarioSpec spec;
  spec.duration_s = 8.0;
  Scenario sc(spec);
  AbsoluteFix extra = sc.fixes()[3];
  extra.t_meas_us += 2'000;
  extra.t_rx_us = extra.t_meas_us;
  const irbnav::core::MotionTruth tr = sc.truthAt(extra.t_meas_us);
  extra.p_n_m = {tr.p_n_m.x(), tr.p_n_m.y(), tr.p_n_m.z()};
  extra.q_nb = {tr.q_nb.w(), tr.q_nb.x(), tr.q_nb.y(), tr.q_nb.z()};
  sc.fixes().insert(sc.fixes().begin() + 4, extra);
  irbnav::core::NavigatorConfig cfg;
  cfg.max_condition = 200.0;
  NavRig<double> rig(cfg);
  rig.run(sc.samples(), sc.byArrival());
  double worst = 0.0;
  for (std::size_t i = 0; i < rig.fixes.size(); ++i) worst = std::max(worst, rig.fixes.at(i).condition);
  if (verbose()) std::printf("\n  2 ms fix gap: worst condition %.3e", worst);
  CHECK(worst > 200.0);
  CHECK(rig.nav.diagnostics().ill_conditioned >= 1u);
  bool flagged = false;
  for (std::size_t i = 0; i < rig.fixes.size(); ++i) {
    flagged = flagged || (rig.fixes.at(i).flags & irbnav::core::kFixIllConditioned) != 0;
  }
  CHECK(flagged);
  CHECK(rig.nav.output().state.p_n_m.allFinite());
  CHECK(rig.nav.output().corrections.accel_bias_b_mps2.allFinite());
}

TEST(Navigator, BiasOffModeUsesTwoFixVelocity) {
  ScenarioSpec spec;
  spec.duration_s = 8.0;
  spec.accel_bias_b_mps2 = Eigen::Vector3d::Zero();
  Scenario sc(spec);
  irbnav::core::NavigatorConfig cfg;
  cfg.bias = irbnav::core::BiasMode::kOff;
  NavRig<double> rig(cfg);
  rig.run(sc.samples(), sc.byArrival());
  CHECK(rig.nav.output().corrections.accel_bias_b_mps2.isZero(0.0));
  const double pos_err = (rig.nav.output().state.p_n_m - sc.truthAt(rig.nav.output().state.t_us).p_n_m).norm();
  CHECK(pos_err < 1e-3);
  for (std::size_t i = 0; i < rig.fixes.size(); ++i) CHECK((rig.fixes.at(i).flags & irbnav::core::kFixBiasEstimated) == 0);
}

TEST(Navigator, OneSimulatedHourKeepsItsCountersAndTimeBase) {
  // 3600 s at 100 Hz, a fix every 2 s arriving 1.5 s late: counters add up, the output time is exactly the
  // newest sample's (no drift in the time base), and the error stays bounded to the end. The whole hour
  // runs in the optimised presets (host-release 1.3 s, aarch64-linux under qemu); the unoptimised ones
  // (debug, ASan, no-malloc: ~90 s for the hour) run its first 10 minutes.
#if defined(IRBNAV_FULL_HOUR_TEST)
  constexpr double kDurationS = 3600.0;
#else
  constexpr double kDurationS = 600.0;
#endif
  ScenarioSpec spec;
  spec.duration_s = kDurationS;
  spec.fix_interval_s = 2.0;
  Scenario sc(spec);
  sc.setLatency([](std::size_t) { return DurationUs{1'500'000}; });
  NavRig<double, 1024, 16, 8> rig;
  rig.run(sc.samples(), sc.byArrival(), INT64_MAX, false);
  const auto& d = rig.nav.diagnostics();
  CHECK_EQUAL(sc.samples().size(), d.imu_samples);
  CHECK_EQUAL(0u, d.imu_rejected);
  CHECK_EQUAL(sc.fixes().size(), d.fixes_applied + rig.queue.size());  // the last arrives with the last sample
  CHECK_EQUAL(0u, d.fixes_too_old + d.fixes_duplicate + d.ill_conditioned + d.windows_truncated);
  CHECK_EQUAL(sc.samples().back().t_meas_us, rig.nav.output().state.t_us);
  CHECK_EQUAL(irbnav::hal::secondsToDuration(kDurationS), rig.nav.output().state.t_us);
  CHECK(rig.nav.output().fix_age_us <= 3'500'000);
  const double pos_err = (rig.nav.output().state.p_n_m - sc.truthAt(rig.nav.output().state.t_us).p_n_m).norm();
  if (verbose()) {
    std::printf("\n  one hour: %llu samples, %u fixes, worst replay %llu steps, end error %.3e m",
                static_cast<unsigned long long>(d.imu_samples), d.fixes_applied,
                static_cast<unsigned long long>(d.replay_steps_max), pos_err);
  }
  CHECK(pos_err < 0.05);
  CHECK(rig.loop.diagnostics().overruns == 0);
}

TEST(Navigator, DriftFromTheDevicesOwnAttitude) {
  // Position-only fixes (after an initial attitude) with a real gyro drift: drift off leaves it
  // uncorrected; drift from the device's AHRS attitude, given in the device's own frame (here a fixed
  // rotation away from ENU, as a NED frame would be), recovers it, because only relative rotations count.
  ScenarioSpec spec;
  spec.duration_s = 12.0;
  Scenario sc(spec);
  for (std::size_t i = 1; i < sc.fixes().size(); ++i) sc.fixes()[i].has_attitude = false;
  const Eigen::Quaterniond q_dev_enu(Eigen::AngleAxisd(M_PI, Eigen::Vector3d(1, 1, 0).normalized()));
  auto runMode = [&](irbnav::core::DriftMode mode, irbnav::core::NavOutput<double>* out,
                     irbnav::core::NavigatorDiagnostics* diag) {
    irbnav::core::NavigatorConfig cfg;
    cfg.drift = mode;
    irbnav::core::SampleHistory<double, 2048> samples;
    irbnav::core::FixHistory<double, 32> fixes;
    irbnav::core::AttitudeHistory<double, 2048> attitudes;
    irbnav::core::Navigator<double> nav(cfg, samples, fixes, &attitudes);
    std::size_t next = 0;
    for (const auto& s : sc.samples()) {
      nav.onImu(s);
      irbnav::hal::AttitudeSample a;
      a.t_meas_us = s.t_meas_us;
      const Eigen::Quaterniond q = q_dev_enu * sc.truthAt(s.t_meas_us).q_nb;
      a.q_nb = {q.w(), q.x(), q.y(), q.z()};
      nav.onDeviceAttitude(a);
      while (next < sc.fixes().size() && sc.fixes()[next].t_meas_us <= s.t_meas_us) nav.onFix(sc.fixes()[next++]);
    }
    *out = nav.output();
    *diag = nav.diagnostics();
  };
  irbnav::core::NavOutput<double> off;
  irbnav::core::NavOutput<double> dev;
  irbnav::core::NavigatorDiagnostics d_off;
  irbnav::core::NavigatorDiagnostics d_dev;
  runMode(irbnav::core::DriftMode::kOff, &off, &d_off);
  runMode(irbnav::core::DriftMode::kDevice, &dev, &d_dev);
  const double drift_err = (dev.corrections.gyro_drift_b_radps - spec.gyro_drift_b_radps).norm();
  const double pos_off = (off.state.p_n_m - sc.truthAt(off.state.t_us).p_n_m).norm();
  const double pos_dev = (dev.state.p_n_m - sc.truthAt(dev.state.t_us).p_n_m).norm();
  if (verbose()) {
    std::printf("\n  device drift: drift err %.3e rad/s; end position err %.3e m (drift off: %.3e m)", drift_err,
                pos_dev, pos_off);
  }
  CHECK(drift_err < 1e-5);
  CHECK(pos_dev < 1e-3);
  CHECK(pos_off > 100.0 * pos_dev);
  CHECK_EQUAL(sc.samples().size(), d_dev.device_attitudes);
  CHECK_EQUAL(0u, d_dev.device_attitude_missing);
}

TEST(Navigator, DeviceAttitudesAreValidated) {
  irbnav::core::SampleHistory<double, 64> samples;
  irbnav::core::FixHistory<double, 8> fixes;
  irbnav::core::AttitudeHistory<double, 64> attitudes;
  irbnav::core::NavigatorConfig cfg;
  cfg.drift = irbnav::core::DriftMode::kDevice;
  irbnav::core::Navigator<double> without(cfg, samples, fixes);
  irbnav::hal::AttitudeSample a;
  a.t_meas_us = 10;
  CHECK(without.onDeviceAttitude(a) == irbnav::hal::Status::kUnsupported);
  irbnav::core::Navigator<double> nav(cfg, samples, fixes, &attitudes);
  CHECK(nav.onDeviceAttitude(a) == irbnav::hal::Status::kOk);
  CHECK(nav.onDeviceAttitude(a) == irbnav::hal::Status::kTimeNotIncreasing);
  a.t_meas_us = 20;
  a.q_nb = {0.5, 0.5, 0.0, 0.0};
  CHECK(nav.onDeviceAttitude(a) == irbnav::hal::Status::kInvalidSample);
  a.q_nb = {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 0.0};
  CHECK(nav.onDeviceAttitude(a) == irbnav::hal::Status::kInvalidSample);
  CHECK_EQUAL(3u, nav.diagnostics().device_attitudes_rejected);
  CHECK_EQUAL(1u, nav.diagnostics().device_attitudes);
}

TEST(Navigator, SplitReplaysGiveTheSameBits) {
  // A budget of 60 strapdown steps per loop step (a fix arrival costs ~1,500): every rewind and replay is
  // spread over many loop steps, and the trajectory is still the on-time one, bit for bit.
  irbnav::core::NavLoopConfig tight;
  tight.budget_replay_steps = 60;
  NavRig<double> on_time;
  NavRig<double> split(irbnav::core::NavigatorConfig{}, tight);
  runOnTimeThenLate(on_time, split,
                    [](std::size_t i) { return i % 2 == 0 ? DurationUs{2'500'000} : DurationUs{700'000}; });
  const auto& d = split.nav.diagnostics();
  const auto& ld = split.loop.diagnostics();
  if (verbose()) {
    std::printf("\n  split replays: %u jobs split, %u restarted, %llu loop steps with a pending replay, %llu overruns",
                d.jobs_split, d.jobs_restarted, static_cast<unsigned long long>(ld.steps_with_pending_replay),
                static_cast<unsigned long long>(ld.overruns));
  }
  CHECK(d.jobs_split > 5u);
  CHECK(ld.steps_with_pending_replay > 20u);  // one derivation per step, then the replay chases the samples
  // The fixes captured at 14.5 s and 15.5 s arrive after the end of the data (17.0 s and 16.2 s): the
  // comparison stops at 14.5 s. The job caught up before the data ended, and no loop step spent more
  // than its budget: the derivations' passes are split too.
  CHECK(!split.nav.busy());
  CHECK(ld.worst_step_replay_steps <= 60u);
  CHECK(ld.worst_step_replay_steps > 0u);
  CHECK(samplesAsOnTime(on_time, split, 14'500'000) > 500);
}

TEST(Navigator, DerivationsSplitAcrossFixArrivalsGiveTheSameBits) {
  // A budget of 8 steps per loop step: a derivation (about 600 steps) spans more than the second between
  // two fixes, so fixes arrive while one runs. Every third fix is 1.8 s late and the others 0.3 s, so a
  // fix captured after the one being derived arrives during its derivation (which goes on), and a late
  // one captured before it arrives too (which begins it again). The trajectory is still the on-time one.
  irbnav::core::NavLoopConfig tight;
  tight.budget_replay_steps = 8;
  NavRig<double> on_time;
  NavRig<double> split(irbnav::core::NavigatorConfig{}, tight);
  runOnTimeThenLate(on_time, split,
                    [](std::size_t i) { return i % 3 == 0 ? DurationUs{1'800'000} : DurationUs{300'000}; });
  const auto& d = split.nav.diagnostics();
  if (verbose()) {
    std::printf("\n  budget 8: %u jobs split, %u restarted, %u out of order, worst loop step %llu steps", d.jobs_split,
                d.jobs_restarted, d.fixes_out_of_order,
                static_cast<unsigned long long>(split.loop.diagnostics().worst_step_replay_steps));
  }
  CHECK(d.jobs_restarted > 3u);
  CHECK(d.fixes_out_of_order > 2u);
  CHECK(split.loop.diagnostics().worst_step_replay_steps <= 8u);
  split.nav.work(UINT64_MAX);  // the job under way when the data ended, finished
  CHECK(!split.nav.busy());
  const auto& fixes = split.nav.fixHistory();
  CHECK(samplesAsOnTime(on_time, split, fixes.at(fixes.size() - 1).fix.t_meas_us) > 500);
}

TEST(Navigator, ADerivationWhoseFirstSampleLeavesTheHistoryBeginsAgainTruncated) {
  // 250 samples (2.5 s) of history, fixes every second 0.2 s late and a budget of 8 steps: a derivation's
  // window (from two fixes back, 2.2 s old when it begins) loses its first sample before the derivation
  // ends. It begins again, finds the window truncated (the two-fix velocity) and the job still finishes.
  ScenarioSpec spec;
  spec.duration_s = 12.0;
  Scenario sc(spec);
  sc.setLatency([](std::size_t) { return DurationUs{200'000}; });
  irbnav::core::NavLoopConfig tight;
  tight.budget_replay_steps = 8;
  NavRig<double, 250> rig(irbnav::core::NavigatorConfig{}, tight);
  rig.run(sc.samples(), sc.byArrival());
  const auto& d = rig.nav.diagnostics();
  if (verbose()) {
    std::printf("\n  2.5 s of history, budget 8: %u windows truncated, %u fixes applied, busy %d", d.windows_truncated,
                d.fixes_applied, rig.nav.busy() ? 1 : 0);
  }
  CHECK(d.windows_truncated > 0u);
  CHECK(d.fixes_applied > 5u);
  CHECK(rig.loop.diagnostics().worst_step_replay_steps <= 8u);
  CHECK(rig.nav.output().position_valid);
}

TEST(Navigator, WhileAReplayIsPendingTheOutputCoastsOnTheOldEstimates) {
  // All fixes on time except the one captured at 6.5 s, which arrives at 8.2 s, with a budget of 20 steps
  // per loop step: an on-time fix's job (its derivation, about 600 steps) ends well before the next fix,
  // but the late one's (two derivations and a replay of ~170 samples) does not, so the on-time fix at
  // 8.5 s arrives while it still runs, and restarts it. Until its replay catches up, the output is bitwise that of a run that never got it;
  // once caught up, bitwise that of the run that had it all along (the replay then catches up the
  // live samples that came meanwhile).
  ScenarioSpec spec;
  spec.duration_s = 12.0;
  Scenario sc(spec);
  std::vector<AbsoluteFix> all = sc.byArrival();
  std::vector<AbsoluteFix> without;
  for (const AbsoluteFix& f : all) {
    if (f.t_meas_us != 6'500'000) without.push_back(f);
  }
  std::vector<AbsoluteFix> late_one = all;
  for (AbsoluteFix& f : late_one) {
    if (f.t_meas_us == 6'500'000) f.t_rx_us = 8'200'000;
  }
  std::stable_sort(late_one.begin(), late_one.end(),
                   [](const AbsoluteFix& a, const AbsoluteFix& b) { return a.t_rx_us < b.t_rx_us; });
  NavRig<double> oracle_without;
  oracle_without.run(sc.samples(), std::vector<AbsoluteFix>(without.begin(), without.end()), 9'400'000);
  irbnav::core::NavLoopConfig tight;
  tight.budget_replay_steps = 20;
  NavRig<double> rig(irbnav::core::NavigatorConfig{}, tight);
  rig.run(sc.samples(), late_one, 9'400'000);
  std::size_t pending = 0;
  bool coasting_equal = true;
  for (std::size_t k = 0; k < rig.outputs.size(); ++k) {
    if (rig.outputs[k].replay_pending && rig.outputs[k].state.t_us >= 8'200'000 &&
        rig.outputs[k].state.t_us < 8'500'000) {  // the fix at 8.5 s joins the job: the premise ends there
      ++pending;
      const bool eq = sameState(rig.outputs[k].state, oracle_without.outputs[k].state);
      if (!eq && coasting_equal && verbose()) {
        std::printf("\n  coasting: first mismatch at %lld us (oracle %lld us), |dp| %.3e",
                    static_cast<long long>(rig.outputs[k].state.t_us),
                    static_cast<long long>(oracle_without.outputs[k].state.t_us),
                    (rig.outputs[k].state.p_n_m - oracle_without.outputs[k].state.p_n_m).norm());
      }
      coasting_equal = coasting_equal && eq;
    }
  }
  if (verbose()) std::printf("\n  one late fix, budget 20: %zu loop steps coasting on the old estimates", pending);
  CHECK(pending > 10u);
  CHECK(coasting_equal);
  // The on-time fix at 8.5 s arrived while the job ran and restarted it; all caught up by 9.4 s, and then
  // bitwise the run that had every fix on time.
  CHECK(rig.nav.diagnostics().jobs_restarted >= 1u);
  CHECK(!rig.nav.busy());
  NavRig<double> oracle_all;
  for (AbsoluteFix& f : all) f.t_rx_us = f.t_meas_us;
  oracle_all.run(sc.samples(), all, 9'400'000);
  CHECK(sameState(oracle_all.nav.output().state, rig.nav.output().state));
}
