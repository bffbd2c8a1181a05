// The error-state filter alone (docs/eskf.md): covariance symmetric and positive through every step and
// update, biases recovered from fixes, an outlier gated (and nothing changed by it), noisy fixes smoothed
// below their noise, the state inside its own 3σ, float following double.
#include "irbnav/core/error_state_filter.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "irbnav/core/so3.hpp"

#include "nav_scenario.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::ErrorStateFilter;
using irbnav::core::FilterConfig;
using irbnav::core::Mat15;
using irbnav::core::UpdateOutcome;
using irbnav::hal::AbsoluteFix;
using irbnav::test::Scenario;
using irbnav::test::ScenarioSpec;

namespace {

bool verbose() { return std::getenv("IRBNAV_TEST_VERBOSE") != nullptr; }

struct RunStats {
  double min_eigen = INFINITY;     // smallest eigenvalue of P over the run, relative to its largest
  double max_asymmetry = 0.0;      // max |P - Pᵀ| / max |P|
  double rms_pos_at_fixes_m = 0.0; // after each update
  double outside_3sigma = 0.0;     // fraction of fix epochs with |δp_axis| > 3σ before the update
  int updates = 0;
  int gated = 0;
  int applied = 0;  // position and attitude updates fused
};

template <typename S>
void checkCovariance(const ErrorStateFilter<S>& f, RunStats& st) {
  const Eigen::Matrix<double, 15, 15> p = f.covariance().template cast<double>();
  const double scale = p.cwiseAbs().maxCoeff();
  st.max_asymmetry = std::fmax(st.max_asymmetry, (p - p.transpose()).cwiseAbs().maxCoeff() / scale);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 15, 15>> es(p);
  st.min_eigen = std::fmin(st.min_eigen, es.eigenvalues().minCoeff() / scale);
}

/// Runs the filter over the scenario with every fix on time; `last` is the filter at the end.
template <typename S>
RunStats runFilter(Scenario& sc, const FilterConfig& cfg, ErrorStateFilter<S>* last = nullptr) {
  ErrorStateFilter<S> f(cfg);
  RunStats st;
  std::size_t next_fix = 0;
  double sum2 = 0.0;
  int outside = 0;
  const std::vector<irbnav::hal::ImuSample>& imu = sc.samples();
  const auto apply = [&](const AbsoluteFix& fx) {
    if (!f.initialised()) {
      CHECK(f.initialise(fx) == irbnav::hal::Status::kOk);
      return;
    }
    const irbnav::core::MotionTruth tr = sc.truthAt(fx.t_meas_us);
    const Mat15<S> p = f.covariance();
    for (int a = 0; a < 3; ++a) {
      const double e = static_cast<double>(f.state().p_n_m(a)) - tr.p_n_m(a);
      if (std::fabs(e) > 3.0 * std::sqrt(static_cast<double>(p(a, a)))) ++outside;
    }
    const auto pos = f.updatePosition(irbnav::core::toVec3<S>(fx.p_n_m), fx.sigma_pos_m);
    const auto att = f.updateAttitude(
        irbnav::core::Quat<S>(static_cast<S>(fx.q_nb[0]), static_cast<S>(fx.q_nb[1]), static_cast<S>(fx.q_nb[2]),
                              static_cast<S>(fx.q_nb[3])),
        fx.sigma_att_rad);
    st.gated += (pos.outcome == UpdateOutcome::kGated) + (att.outcome == UpdateOutcome::kGated);
    st.applied += (pos.outcome == UpdateOutcome::kApplied) + (att.outcome == UpdateOutcome::kApplied);
    ++st.updates;
    sum2 += (f.state().p_n_m.template cast<double>() - tr.p_n_m).squaredNorm();
    checkCovariance(f, st);
  };
  f.primeSample(imu[0]);
  for (std::size_t k = 1; k < imu.size(); ++k) {
    // A fix between two samples: stop at its capture time; one at a sample's time: after that sample.
    while (next_fix < sc.fixes().size() && sc.fixes()[next_fix].t_meas_us < imu[k].t_meas_us) {
      const AbsoluteFix& fx = sc.fixes()[next_fix++];
      f.predictTo(imu[k], fx.t_meas_us);
      apply(fx);
    }
    f.predict(imu[k]);
    while (next_fix < sc.fixes().size() && sc.fixes()[next_fix].t_meas_us == imu[k].t_meas_us) {
      apply(sc.fixes()[next_fix++]);
    }
  }
  st.rms_pos_at_fixes_m = std::sqrt(sum2 / st.updates);
  st.outside_3sigma = static_cast<double>(outside) / (3.0 * st.updates);
  if (last != nullptr) *last = f;
  return st;
}

/// A minute of the hand-held walk with IRB-like fixes every second (0.3 m, 1°).
ScenarioSpec noisyMinute() {
  ScenarioSpec spec;
  spec.duration_s = 60.0;
  spec.fix_sigma_pos_m = 0.3;
  spec.fix_sigma_att_rad = 0.017;
  return spec;
}

FilterConfig biasedWalkConfig() {
  FilterConfig cfg;
  cfg.init_sigma_gyro_bias_radps = 0.05;  // the scenario's drift is 0.027 rad/s
  return cfg;
}

}  // namespace

TEST_GROUP(ErrorStateFilter){};

TEST(ErrorStateFilter, ExactFixesRecoverBothBiasesAndKeepTheCovarianceValid) {
  ScenarioSpec spec;
  spec.duration_s = 60.0;
  Scenario sc(spec);
  ErrorStateFilter<double> f;
  const RunStats st = runFilter<double>(sc, biasedWalkConfig(), &f);
  const Eigen::Vector3d ba_err = f.corrections().accel_bias_b_mps2 - spec.accel_bias_b_mps2;
  const Eigen::Vector3d bg_err = f.corrections().gyro_drift_b_radps - spec.gyro_drift_b_radps;
  if (verbose()) {
    std::printf("\n  exact fixes, 60 s: accel bias err %.2e m/s2, gyro err %.2e rad/s, rms pos %.2e m, "
                "min eig %.1e, asym %.1e, outside 3sigma %.3f",
                ba_err.norm(), bg_err.norm(), st.rms_pos_at_fixes_m, st.min_eigen, st.max_asymmetry,
                st.outside_3sigma);
  }
  CHECK(st.updates >= 58);
  CHECK_EQUAL(2 * st.updates, st.applied);
  CHECK(st.min_eigen > 0.0);
  CHECK_EQUAL(0.0, st.max_asymmetry);  // symmetric bit for bit: what a snapshot's upper triangle needs
  CHECK(ba_err.norm() < 0.01);   // truth 0.10 m/s²
  CHECK(bg_err.norm() < 1e-3);   // truth 0.027 rad/s
  CHECK(st.rms_pos_at_fixes_m < 0.02);
  CHECK_EQUAL(0, st.gated);
}

TEST(ErrorStateFilter, NoisyFixesAreSmoothedBelowTheirNoiseAndTheStateStaysInsideItsCovariance) {
  ScenarioSpec spec;
  spec.duration_s = 120.0;
  spec.fix_sigma_pos_m = 0.3;
  spec.fix_sigma_att_rad = 1.0 * M_PI / 180.0;
  Scenario sc(spec);
  FilterConfig cfg = biasedWalkConfig();
  // The scenario's IMU has its constant biases and no noise: tell the filter so.
  cfg.noise.accel_white_mps2_per_sqrt_hz = 1e-4;
  cfg.noise.gyro_white_radps_per_sqrt_hz = 1e-5;
  const RunStats st = runFilter<double>(sc, cfg);
  if (verbose()) {
    std::printf("\n  0.3 m / 1 deg fixes: rms pos after update %.3f m, outside 3 sigma %.3f, gated %d",
                st.rms_pos_at_fixes_m, st.outside_3sigma, st.gated);
  }
  // 3D: a reset to the fix would give 0.3·√3 = 0.52 m; measured 0.29 m (the tilt, observed through the
  // positions and the 1° attitudes, limits the velocity and so the smoothing: docs/eskf.md).
  CHECK(st.rms_pos_at_fixes_m < 0.35);
  CHECK(st.outside_3sigma < 0.05);
  CHECK(st.min_eigen > 0.0);
  CHECK(st.gated <= 2);  // χ²(3) at 99.9 %: about 0.1 % of the 238 updates
}

TEST(ErrorStateFilter, AnOutlierIsGatedAndChangesNothing) {
  ScenarioSpec spec;
  spec.duration_s = 20.0;
  Scenario sc(spec);
  ErrorStateFilter<double> f;
  runFilter<double>(sc, biasedWalkConfig(), &f);
  const Eigen::Vector3d p_before = f.state().p_n_m;
  const Mat15<double> cov_before = f.covariance();
  const auto r = f.updatePosition(p_before + Eigen::Vector3d(20.0, 0.0, 0.0), 0.3);
  CHECK(r.outcome == UpdateOutcome::kGated);
  CHECK(r.mahalanobis2 > 300.0);  // 20² / (σ² + 1 m² gate floor)
  CHECK(f.state().p_n_m == p_before);
  CHECK(f.covariance() == cov_before);
  const auto ok = f.updatePosition(p_before + Eigen::Vector3d(0.1, 0.0, 0.0), 0.3);
  CHECK(ok.outcome == UpdateOutcome::kApplied);
  CHECK(f.updatePosition(Eigen::Vector3d(NAN, 0, 0), 0.3).outcome == UpdateOutcome::kInvalid);
}

TEST(ErrorStateFilter, FloatFollowsDouble) {
  Scenario sc(noisyMinute());
  ErrorStateFilter<double> d;
  ErrorStateFilter<float> s;
  runFilter<double>(sc, biasedWalkConfig(), &d);
  const RunStats st = runFilter<float>(sc, biasedWalkConfig(), &s);
  const double dp = (d.state().p_n_m - s.state().p_n_m.cast<double>()).norm();
  if (verbose()) std::printf("\n  float vs double after 60 s: %.2e m, min eig %.1e", dp, st.min_eigen);
  CHECK(dp < 0.01);
  CHECK(st.min_eigen > 0.0);
  CHECK_EQUAL(2 * st.updates, st.applied);  // float S is tiny (det ≈ 1e-18): still fused
}

namespace {
// A walk on a level floor: the handheld walk's path and attitude without its vertical bounce.
irbnav::core::SyntheticMotion levelWalk() {
  const irbnav::core::Harmonic p[3] = {{0.0, 0.0, 0.0, 5.0, 0.2, 0.0}, {0.0, 0.0, 0.0, 3.0, 0.3, 0.4}, {1.2}};
  const irbnav::core::Harmonic e[3] = {{0.2, 0.05, 0.0, 0.6, 0.25, 0.0}, {0.05, 0.0, 0.0, 0.15, 1.1, 0.3},
                                       {-0.03, 0.0, 0.0, 0.25, 0.7, 0.5}};
  return irbnav::core::SyntheticMotion(p, e);
}

/// 60 s of level walking with noisy position fixes every 5 s.
ScenarioSpec sparseLevelWalk() {
  ScenarioSpec spec;
  spec.motion = levelWalk();
  spec.duration_s = 60.0;
  spec.fix_interval_s = 5.0;
  spec.fix_sigma_pos_m = 0.3;
  return spec;
}

double verticalVelocityRms(Scenario& sc, const FilterConfig& cfg, std::uint32_t* paused = nullptr) {
  ErrorStateFilter<double> f(cfg);
  const std::vector<irbnav::hal::ImuSample>& imu = sc.samples();
  std::size_t next_fix = 0;
  double sum2 = 0.0;
  int n = 0;
  f.primeSample(imu[0]);
  for (std::size_t k = 1; k < imu.size(); ++k) {
    f.predict(imu[k]);
    while (next_fix < sc.fixes().size() && sc.fixes()[next_fix].t_meas_us == imu[k].t_meas_us) {
      const AbsoluteFix& fx = sc.fixes()[next_fix++];
      if (!f.initialised()) {
        f.initialise(fx);
      } else {
        f.updatePosition(irbnav::core::toVec3<double>(fx.p_n_m), fx.sigma_pos_m);
      }
    }
    if (f.initialised() && imu[k].t_meas_us > 10 * irbnav::hal::kUsPerS) {
      const double e = f.state().v_n_mps.z() - sc.truthAt(imu[k].t_meas_us).v_n_mps.z();
      sum2 += e * e;
      ++n;
    }
  }
  if (paused != nullptr) *paused = f.pedestrianPaused();
  return std::sqrt(sum2 / n);
}
}  // namespace

TEST(ErrorStateFilter, LevelWalkingBoundsTheVerticalVelocityBetweenSparseFixes) {
  Scenario sc(sparseLevelWalk());
  FilterConfig plain = biasedWalkConfig();
  FilterConfig level = plain;
  level.pedestrian.level_walking = true;
  const double e_plain = verticalVelocityRms(sc, plain);
  const double e_level = verticalVelocityRms(sc, level);
  if (verbose()) std::printf("\n  vertical velocity rms: plain %.3f m/s, level walking %.3f m/s", e_plain, e_level);
  CHECK(e_level < 0.5 * e_plain);
}

TEST(ErrorStateFilter, APhoneRotatingFasterThanTheThresholdPausesTheConstraints) {
  Scenario sc(sparseLevelWalk());
  FilterConfig level = biasedWalkConfig();
  level.pedestrian.level_walking = true;
  level.pedestrian.max_gyro_rms_radps = 10.0;  // this walk turns at well under 10 rad/s: never paused
  FilterConfig swinging = level;
  swinging.pedestrian.max_gyro_rms_radps = 0.01;  // and at more than 0.01 rad/s: always paused
  std::uint32_t paused_level = 0;
  std::uint32_t paused_swinging = 0;
  const double e_level = verticalVelocityRms(sc, level, &paused_level);
  const double e_swinging = verticalVelocityRms(sc, swinging, &paused_swinging);
  if (verbose()) {
    std::printf("\n  vertical velocity rms: constrained %.3f m/s, paused %.3f m/s (%u updates paused)", e_level,
                e_swinging, static_cast<unsigned>(paused_swinging));
  }
  CHECK_EQUAL(0u, paused_level);
  CHECK(paused_swinging > 200u);  // one every 250 ms over 60 s, less the start
  CHECK(e_swinging > 2.0 * e_level);
}

TEST(ErrorStateFilter, TheWalkingSpeedIsLearntAtTheFixes) {
  ScenarioSpec spec;
  spec.motion = irbnav::core::SyntheticMotion::courtyardWalk();  // 1.2 m/s on average
  spec.duration_s = 40.0;
  spec.accel_bias_b_mps2.setZero();
  spec.gyro_drift_b_radps.setZero();
  Scenario sc(spec);
  FilterConfig cfg;
  cfg.pedestrian.walking_speed = true;
  ErrorStateFilter<double> f;
  runFilter<double>(sc, cfg, &f);
  if (verbose()) std::printf("\n  learnt walking speed %.3f m/s", f.walkingSpeedMps());
  DOUBLES_EQUAL(1.2, f.walkingSpeedMps(), 0.25);
}

namespace {
/// Runs a filter through a noisy walk with the pedestrian constraints on, saves it mid-block at `t_save`
/// (a covariance block half accumulated, speed learnt), restores the snapshot into a new filter of the same
/// configuration, and runs both to the end: they must agree bit for bit.
template <typename S>
void checkSnapshotContinuesBitForBit() {
  ScenarioSpec spec;
  spec.duration_s = 12.0;
  spec.fix_sigma_pos_m = 0.3;
  spec.fix_sigma_att_rad = 0.017;
  Scenario sc(spec);
  FilterConfig cfg = biasedWalkConfig();
  cfg.pedestrian.level_walking = true;
  cfg.pedestrian.walking_speed = true;
  cfg.pedestrian.speed_learning_max_sigma_mps = 10.0;  // learn from every fix: the speed memory is saved too
  cfg.pedestrian.standstill = true;                    // and the standstill detector's
  cfg.pedestrian.standstill_accel_std_mps2 = 1.0;
  cfg.pedestrian.walking_direction = true;             // and the walking direction's, with its window
  cfg.fix_noise_learning_fixes = 5;                    // and the fixes' learnt noise
  for (auto& m : cfg.pedestrian.by_mode) m.direction_sigma_mps = 0.45f;  // and the carrying mode's window
  ErrorStateFilter<S> a(cfg);
  ErrorStateFilter<S> b(cfg);
  irbnav::core::FilterSnapshot<S> snap;
  const irbnav::hal::TimeUs t_save = 7'030'000;  // 30 ms into a 50 ms block
  bool restored = false;
  std::size_t next_fix = 0;
  for (const irbnav::hal::ImuSample& s : sc.samples()) {
    for (ErrorStateFilter<S>* f : {&a, &b}) {
      if (f == &b && !restored) continue;
      f->predict(s);
    }
    if (s.t_meas_us == t_save) {
      a.save(snap);
      b.restore(snap);
      restored = true;
    }
    while (next_fix < sc.fixes().size() && sc.fixes()[next_fix].t_meas_us == s.t_meas_us) {
      const AbsoluteFix& fx = sc.fixes()[next_fix++];
      for (ErrorStateFilter<S>* f : {&a, &b}) {
        if (f == &b && !restored) continue;
        if (!f->initialised()) {
          f->initialise(fx);
          continue;
        }
        f->updatePosition(irbnav::core::toVec3<S>(fx.p_n_m), fx.sigma_pos_m);
        const irbnav::core::Quat<S> q(static_cast<S>(fx.q_nb[0]), static_cast<S>(fx.q_nb[1]),
                                      static_cast<S>(fx.q_nb[2]), static_cast<S>(fx.q_nb[3]));
        f->updateAttitude(q, fx.sigma_att_rad);
      }
    }
  }
  CHECK(restored);
  CHECK(a.walkingSpeedMps() > S(0));
  CHECK(a.state().t_us == b.state().t_us);
  CHECK(a.state().p_n_m == b.state().p_n_m);
  CHECK(a.state().v_n_mps == b.state().v_n_mps);
  CHECK(a.state().q_nb.coeffs() == b.state().q_nb.coeffs());
  CHECK(a.corrections().accel_bias_b_mps2 == b.corrections().accel_bias_b_mps2);
  CHECK(a.covariance() == b.covariance());
  CHECK(a.walkingSpeedMps() == b.walkingSpeedMps());
  CHECK(a.walkingDirectionFixes() > 3);
  CHECK(a.carryingMode() != irbnav::core::CarryingMode::kUnknown);
  CHECK(a.carryingMode() == b.carryingMode());
  CHECK(a.walkingDirectionB() == b.walkingDirectionB());
  CHECK(a.fixNoiseScale2() == b.fixNoiseScale2());
  CHECK(a.fixNoiseScale2() != S(1));
  CHECK(a.radiusScale() == b.radiusScale());  // the radius's learnt scale is in the snapshot too
  CHECK(a.radiusScale() != static_cast<S>(cfg.radius_scale));
  CHECK(a.horizontalRadius95M() == b.horizontalRadius95M());
  // The snapshot is the smaller record: no configuration, half the covariance (105 of its 225 values
  // left out).
  CHECK(sizeof(irbnav::core::FilterSnapshot<S>) + sizeof(FilterConfig) + 105 * sizeof(S) <=
        sizeof(ErrorStateFilter<S>));
}
}  // namespace

TEST(ErrorStateFilter, ASnapshotContinuesBitForBitDouble) { checkSnapshotContinuesBitForBit<double>(); }
TEST(ErrorStateFilter, ASnapshotContinuesBitForBitFloat) { checkSnapshotContinuesBitForBit<float>(); }

namespace {
template <typename S>
double sparsePropagationError() {
  irbnav::core::Pcg32 rng(5);
  Eigen::Matrix<double, 15, 15> a;
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 15; ++j) a(i, j) = rng.gaussian();
  }
  const Mat15<S> p = (a * a.transpose() + Eigen::Matrix<double, 15, 15>::Identity()).cast<S>();
  const irbnav::core::Mat3<S> c =
      (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * 0.05).cast<S>();
  const irbnav::core::Vec3<S> dv(S(0.3), S(-0.2), S(0.45));
  const S t = S(0.05);
  const Mat15<S> f = irbnav::core::blockTransition<S>(c, dv, t);
  const Mat15<S> dense = f * p * f.transpose();
  Mat15<S> sparse = p;
  irbnav::core::propagateBlock<S>(sparse, c, dv, t);
  return (sparse - dense).template cast<double>().cwiseAbs().maxCoeff() / dense.template cast<double>().cwiseAbs().maxCoeff();
}
}  // namespace

TEST(ErrorStateFilter, TheSparsePropagationIsTheDenseOne) {
  CHECK(sparsePropagationError<double>() < 1e-14);
  CHECK(sparsePropagationError<float>() < 1e-6);
}

TEST(ErrorStateFilter, ProcessNoiseFromAGradeUsesItsDensities) {
  const irbnav::core::SensorGrade* g = irbnav::core::findSensorGrade("gx3-35");
  CHECK(g != nullptr);
  const irbnav::core::ProcessNoise n = irbnav::core::processNoiseFromGrade(*g);
  // The datasheet's 80 µg/√Hz and 0.03 °/s/√Hz (sensor_error_model.hpp).
  DOUBLES_EQUAL(80e-6 * 9.80665, n.accel_white_mps2_per_sqrt_hz, 2e-6);
  DOUBLES_EQUAL(0.03 * M_PI / 180.0, n.gyro_white_radps_per_sqrt_hz, 2e-6);
  const irbnav::core::ProcessNoise n2 = irbnav::core::processNoiseFromGrade(*g, 3.0);
  DOUBLES_EQUAL(3.0 * n.gyro_bias_walk_radps_per_sqrt_s, n2.gyro_bias_walk_radps_per_sqrt_s, 1e-15);
}

// An IMU gap (an unplug): the strapdown coasts across it, and the filter's velocity and attitude variances
// grow by the unmeasured motion, (gap_accel · Δt)² and (gap_rate · Δt)², so the first fix after it is fused,
// not gated (on the real walks a gapped swinging walk went from 6 fixes gated and 5.7 m to none and 0.46 m:
// docs/live.md).
TEST(ErrorStateFilter, AGapGrowsTheVelocityAndAttitudeVariancesByTheUnmeasuredMotion) {
  ErrorStateFilter<double> f;
  irbnav::hal::ImuSample s;
  s.kind = irbnav::hal::ImuKind::kRate;
  s.f_b_mps2 = {0.0, 0.0, 9.80665};
  s.t_meas_us = 0;
  f.primeSample(s);
  AbsoluteFix fx;
  fx.t_meas_us = 0;
  fx.has_attitude = true;
  CHECK(f.initialise(fx) == irbnav::hal::Status::kOk);
  for (int k = 1; k <= 10; ++k) {
    s.t_meas_us = k * 10'000;
    CHECK(f.predict(s) == irbnav::hal::Status::kOk);
  }
  const Mat15<double> before = f.covariance();
  s.t_meas_us += 1'000'000;  // 1 s without samples
  CHECK(f.predict(s) == irbnav::hal::Status::kGap);
  const Mat15<double> after = f.covariance();
  const FilterConfig& c = f.config();
  for (int i = 0; i < 3; ++i) {
    CHECK(after(3 + i, 3 + i) - before(3 + i, 3 + i) >= c.gap_accel_mps2 * c.gap_accel_mps2);  // velocity
    CHECK(after(6 + i, 6 + i) - before(6 + i, 6 + i) >= c.gap_rate_radps * c.gap_rate_radps);  // attitude
  }
  CHECK(after(0, 0) > before(0, 0));  // the coasted position, from the velocity error over the gap
}

// A wrong scene match claims the usual σ: 5 % of the fixes displaced by 5 m pass the gate (its 1 m floor
// puts it near 10 m), and the Huber weight keeps them from pulling the estimate their whole way.
TEST(ErrorStateFilter, HuberWeightingLimitsWhatFivePercentOfFiveMetreOutliersDo) {
  Scenario sc(noisyMinute());
  for (std::size_t i = 3; i < sc.fixes().size(); i += 20) sc.fixes()[i].p_n_m[0] += 5.0;
  FilterConfig full = biasedWalkConfig();
  full.fix_huber_k = 0.0;
  FilterConfig huber = biasedWalkConfig();
  huber.fix_huber_k = 2.0;
  const RunStats a = runFilter<double>(sc, full);
  const RunStats b = runFilter<double>(sc, huber);
  if (verbose()) {
    std::printf("\n  rms at the fixes: fused in full %.3f m, Huber %.3f m", a.rms_pos_at_fixes_m, b.rms_pos_at_fixes_m);
  }
  CHECK(b.rms_pos_at_fixes_m < 0.8 * a.rms_pos_at_fixes_m);
  CHECK(b.min_eigen > -1e-9);
}

namespace {
/// The heading error after each fix, its worst over the run and its rms, rad: the noisy minute with every
/// 20th fix (from the 4th) turned 20° about the vertical, its σ unchanged (a wrong scene match).
struct HeadingRun {
  double worst_rad = 0.0;
  double rms_rad = 0.0;
};

HeadingRun runTurnedFixes(double huber_k) {
  Scenario sc(noisyMinute());
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(20.0 * 3.14159265358979 / 180.0, Eigen::Vector3d::UnitZ()));
  for (std::size_t i = 3; i < sc.fixes().size(); i += 20) {
    AbsoluteFix& fx = sc.fixes()[i];
    const Eigen::Quaterniond q = turn * Eigen::Quaterniond(fx.q_nb[0], fx.q_nb[1], fx.q_nb[2], fx.q_nb[3]);
    fx.q_nb = {q.w(), q.x(), q.y(), q.z()};
  }
  FilterConfig cfg = biasedWalkConfig();
  cfg.fix_huber_k = huber_k;
  ErrorStateFilter<double> f(cfg);
  HeadingRun out;
  double sum2 = 0.0;
  int n = 0;
  std::size_t next_fix = 0;
  for (const irbnav::hal::ImuSample& s : sc.samples()) {
    f.predict(s);
    while (next_fix < sc.fixes().size() && sc.fixes()[next_fix].t_meas_us == s.t_meas_us) {
      const AbsoluteFix& fx = sc.fixes()[next_fix++];
      if (!f.initialised()) {
        f.initialise(fx);
        continue;
      }
      f.updatePosition(irbnav::core::toVec3<double>(fx.p_n_m), fx.sigma_pos_m);
      f.updateAttitude(irbnav::core::Quat<double>(fx.q_nb[0], fx.q_nb[1], fx.q_nb[2], fx.q_nb[3]), fx.sigma_att_rad);
      const Eigen::Vector3d e = irbnav::core::logQuat<double>(sc.truthAt(fx.t_meas_us).q_nb * f.state().q_nb.conjugate());
      out.worst_rad = std::fmax(out.worst_rad, std::fabs(e.z()));
      sum2 += e.z() * e.z();
      ++n;
    }
  }
  out.rms_rad = std::sqrt(sum2 / n);
  return out;
}
}  // namespace

// A fix whose attitude is 20° off (5 % of them) passes the gate (its floor puts it near 57°) and is weighed
// down by the Huber weight: the heading error it leaves is about half what fusing it in full does (8° at
// worst against 14°, rms 1.3° against 2.5°; docs/eskf.md, "The gate").
TEST(ErrorStateFilter, HuberWeightingLimitsWhatFixesTwentyDegreesOffDoToTheHeading) {
  const HeadingRun full = runTurnedFixes(0.0);
  const HeadingRun huber = runTurnedFixes(2.0);
  if (verbose()) {
    std::printf("\n  heading after the fixes: fused in full worst %.2f deg rms %.2f deg; Huber worst %.2f deg rms %.2f deg",
                full.worst_rad * 57.2958, full.rms_rad * 57.2958, huber.worst_rad * 57.2958, huber.rms_rad * 57.2958);
  }
  CHECK(huber.worst_rad < 0.7 * full.worst_rad);
  CHECK(huber.rms_rad < 0.65 * full.rms_rad);
  CHECK(huber.worst_rad < 10.0 * 3.14159265358979 / 180.0);
}

namespace {
struct RadiusRun {
  double within = 0.0;        // share of the samples whose horizontal error is inside the radius
  double grew_between = 0.0;  // share of the fix intervals over which the radius grew
  double scale = 0.0;         // the learnt factor at the end
};

/// The noisy walk with IRB-like fixes every `interval_s` s on time: at every sample, the true horizontal
/// error against the reported radius.
RadiusRun runRadius(double interval_s, double radius_scale, int learning, double stated_sigma_factor = 1.0) {
  ScenarioSpec spec = noisyMinute();
  spec.fix_interval_s = interval_s;
  Scenario sc(spec);
  FilterConfig cfg = biasedWalkConfig();
  cfg.radius_scale = radius_scale;
  cfg.radius_learning_fixes = learning;
  ErrorStateFilter<double> f(cfg);
  RadiusRun out;
  std::size_t next_fix = 0, inside = 0, counted = 0, intervals = 0, grew = 0;
  double r_after_fix = -1.0, r_before_fix = -1.0;
  for (const irbnav::hal::ImuSample& s : sc.samples()) {
    f.predict(s);
    if (f.initialised()) r_before_fix = f.horizontalRadius95M();
    while (next_fix < sc.fixes().size() && sc.fixes()[next_fix].t_meas_us == s.t_meas_us) {
      const AbsoluteFix& fx = sc.fixes()[next_fix++];
      if (!f.initialised()) {
        f.initialise(fx);
      } else {
        f.updatePosition(irbnav::core::toVec3<double>(fx.p_n_m), fx.sigma_pos_m * stated_sigma_factor);
        f.updateAttitude(irbnav::core::Quat<double>(fx.q_nb[0], fx.q_nb[1], fx.q_nb[2], fx.q_nb[3]), fx.sigma_att_rad);
        if (r_after_fix > 0.0) {
          ++intervals;
          grew += r_before_fix > r_after_fix ? 1 : 0;
        }
      }
      r_after_fix = f.horizontalRadius95M();
    }
    if (!f.initialised() || s.t_meas_us < 5'000'000) continue;  // once the biases have settled
    const double r = f.horizontalRadius95M();
    CHECK(r > 0.0 && std::isfinite(r));
    const Eigen::Vector3d e = f.state().p_n_m - sc.truthAt(s.t_meas_us).p_n_m;
    ++counted;
    inside += e.head<2>().norm() <= r ? 1 : 0;
  }
  out.within = static_cast<double>(inside) / static_cast<double>(counted);
  out.grew_between = static_cast<double>(grew) / static_cast<double>(intervals);
  out.scale = f.radiusScale();
  return out;
}
}  // namespace

TEST(ErrorStateFilter, TheRadiusGrowsBetweenFixesAndCoversTheErrorOfASimulatedWalk) {
  // The simulated walk's sensor is the filter's own noise model, so the covariance is near the error's:
  // the radius as the covariance says (λ = 1) covers about 95 %, and the learnt λ stays near 1.
  for (double interval_s : {1.0, 2.0}) {
    const RadiusRun plain = runRadius(interval_s, 1.0, 0);
    const RadiusRun learnt = runRadius(interval_s, 1.0, 5);
    if (verbose()) {
      std::printf("interval %.0f s: within %.3f (learnt %.3f, lambda %.2f), grew over %.2f of the intervals\n",
                  interval_s, plain.within, learnt.within, learnt.scale, plain.grew_between);
    }
    CHECK(plain.grew_between > 0.99);
    CHECK(plain.within > 0.90 && plain.within < 0.995);
    CHECK(learnt.within > 0.85 && learnt.within < 0.995);  // λ from 5 fixes is noisy: ±20 %
    CHECK(learnt.scale > 0.7 && learnt.scale < 1.5);
  }
  // Fixes that state a third of their noise make the filter understate its error: its radius covers much
  // less, and the scale learnt from the fixes' innovations brings it back.
  const RadiusRun over = runRadius(1.0, 1.0, 0, 1.0 / 3.0);
  const RadiusRun over_learnt = runRadius(1.0, 1.0, 5, 1.0 / 3.0);
  if (verbose()) {
    std::printf("overconfident: within %.3f, learnt %.3f (lambda %.2f)\n", over.within, over_learnt.within,
                over_learnt.scale);
  }
  CHECK(over.within < 0.85);
  CHECK(over_learnt.scale > 1.3);
  CHECK(over_learnt.within > over.within + 0.05);
}
