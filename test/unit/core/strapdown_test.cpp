// Accuracy of the strapdown against closed-form motion (docs/accuracy/strapdown.md). Every bound is stated beside its
// test, a few times above the error measured when the test was written (docs/accuracy/strapdown.md lists
// the measured figures); IRBNAV_TEST_VERBOSE=1 prints them again.
#include "irbnav/core/strapdown.hpp"

#include "irbnav/core/so3.hpp"
#include "irbnav/core/strapdown_check.hpp"
#include "irbnav/core/synthetic_motion.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::NavState;
using irbnav::core::PositionIntegration;
using irbnav::core::runStrapdownCheck;
using irbnav::core::Strapdown;
using irbnav::core::StrapdownConfig;
using irbnav::core::StrapdownErrors;
using irbnav::core::SyntheticImu;
using irbnav::core::SyntheticMotion;
using irbnav::hal::ImuKind;

namespace {

constexpr double kG = 9.80665;
constexpr irbnav::hal::DurationUs k100Hz = 10'000;

void report(const char* name, const StrapdownErrors& e) {
  if (std::getenv("IRBNAV_TEST_VERBOSE") == nullptr) return;
  std::printf("\n  %-34s pos %.3e m  vel %.3e m/s  att %.3e rad (max %.3e m, %.3e m/s, %.3e rad)", name,
              e.pos_final_m, e.vel_final_mps, e.att_final_rad, e.pos_max_m, e.vel_max_mps, e.att_max_rad);
}

template <typename S>
StrapdownErrors runCheck(const char* name, const SyntheticMotion& m, ImuKind kind, double duration_s,
                    const StrapdownConfig& cfg = StrapdownConfig{}) {
  const StrapdownErrors e = runStrapdownCheck<S>(SyntheticImu(m, k100Hz, kind, kG), duration_s, cfg);
  report(name, e);
  CHECK_EQUAL(0, e.rejected);
  return e;
}

SyntheticMotion tiltedStill() { return SyntheticMotion::stationary(0.7, -0.35, 0.52, Eigen::Vector3d(3, -2, 1)); }

}  // namespace

TEST_GROUP(Strapdown){};

TEST(Strapdown, Stationary60sDouble) {
  const StrapdownErrors r = runCheck<double>("stationary rate double", tiltedStill(), ImuKind::kRate, 60.0);
  CHECK_EQUAL(6000, r.steps);
  CHECK(r.pos_max_m < 1e-9);  // the bound
  CHECK(r.att_max_rad < 1e-12);
  const StrapdownErrors i = runCheck<double>("stationary incr double", tiltedStill(), ImuKind::kIncrement, 60.0);
  CHECK(i.pos_max_m < 1e-9);
}

TEST(Strapdown, Stationary60sFloat) {
  // Float: rotating g (9.8 m/s²) by a float C_nb leaves a residual of ~ε·g = 1e-6 m/s², which integrates
  // twice to ~2 mm over 60 s. Bound: 1 cm in position, 1e-3 m/s in velocity.
  const StrapdownErrors r = runCheck<float>("stationary rate float", tiltedStill(), ImuKind::kRate, 60.0);
  CHECK(r.pos_max_m < 1e-2);
  CHECK(r.vel_max_mps < 1e-3);
  CHECK(r.att_max_rad < 1e-5);
}

TEST(Strapdown, ConstantYawRate) {
  // 0.5 rad/s for 60 s = 4.8 turns: the exact exponential leaves only rounding.
  const SyntheticMotion m = SyntheticMotion::constantYawRate(0.5);
  const StrapdownErrors d = runCheck<double>("yaw rate double", m, ImuKind::kRate, 60.0);
  CHECK(d.att_final_rad < 1e-10);
  CHECK(d.pos_max_m < 1e-8);
  const StrapdownErrors f = runCheck<float>("yaw rate float", m, ImuKind::kRate, 60.0);
  CHECK(f.att_final_rad < 1e-4);
  const StrapdownErrors i = runCheck<double>("yaw rate incr double", m, ImuKind::kIncrement, 60.0);
  CHECK(i.att_final_rad < 1e-10);
}

TEST(Strapdown, ConstantAcceleration) {
  // p = v0 t + a t²/2 is integrated exactly by both position rules (body f constant, no rotation).
  const SyntheticMotion m =
      SyntheticMotion::constantAcceleration(Eigen::Vector3d(0.5, -0.3, 0.1), Eigen::Vector3d(1.0, 0.2, 0.0));
  for (PositionIntegration pi : {PositionIntegration::kPolynomial, PositionIntegration::kTrapezoidal}) {
    StrapdownConfig cfg;
    cfg.position = pi;
    const StrapdownErrors d = runCheck<double>("const accel double", m, ImuKind::kRate, 30.0, cfg);
    CHECK(d.pos_final_m < 1e-8);  // 30 s, ~300 m travelled
    CHECK(d.vel_final_mps < 1e-9);
  }
  const StrapdownErrors f = runCheck<float>("const accel float", m, ImuKind::kRate, 30.0);
  CHECK(f.pos_final_m < 0.05);  // float position resolution at 300 m is 3e-5 m; accumulated over 3000 steps
}

TEST(Strapdown, CircleOneLap) {
  // 1 m/s on a 5 m radius: one lap is 10π s. Closed-form f_b = (0, v²/r, g), ω_b = (0, 0, v/r).
  const SyntheticMotion m = SyntheticMotion::circle(5.0, 1.0);
  const double lap_s = 10.0 * M_PI;
  StrapdownConfig poly;
  poly.position = PositionIntegration::kPolynomial;
  StrapdownConfig trap;
  trap.position = PositionIntegration::kTrapezoidal;
  const StrapdownErrors p = runCheck<double>("circle lap polynomial", m, ImuKind::kRate, lap_s, poly);
  const StrapdownErrors t = runCheck<double>("circle lap trapezoidal", m, ImuKind::kRate, lap_s, trap);
  CHECK(p.pos_max_m < 1e-6);
  CHECK(t.pos_max_m < 1e-4);
  CHECK(p.att_max_rad < 1e-10);
  CHECK(p.pos_max_m < t.pos_max_m);  // the higher-order rule is the better one on curved paths
  const StrapdownErrors i = runCheck<double>("circle lap increments", m, ImuKind::kIncrement, lap_s, poly);
  CHECK(i.pos_max_m < 1e-6);  // measured 1.2e-8 m
  const StrapdownErrors f = runCheck<float>("circle lap float", m, ImuKind::kRate, lap_s, poly);
  CHECK(f.pos_max_m < 2e-3);
}

TEST(Strapdown, ConingAttitudeStaysBounded) {
  // Coning at 1 Hz with a 0.1 rad half-angle, 60 s: a hard case for 100 Hz samples (ΩΔt = 0.063 rad).
  // From increments (exact ∫ω dt) the two-sample coning correction leaves a tiny error. From *sampled*
  // rates, the linear model's amplitude error W(ΩΔt)²/12 on the rotating rate vector is a pseudo-coning
  // drift of ~2e-5 rad/s (measured 1.2e-3 rad after 60 s): the sampling limit of the rate model,
  // documented in docs/accuracy/strapdown.md. The plain first-order update (no coning term) is far worse
  // from increments (checked below, so this test tells the two apart).
  const SyntheticMotion m = SyntheticMotion::coning(0.1, 2.0 * M_PI);
  const StrapdownErrors d = runCheck<double>("coning rate double", m, ImuKind::kRate, 60.0);
  CHECK(d.att_max_rad < 3e-3);
  const StrapdownErrors i = runCheck<double>("coning incr double", m, ImuKind::kIncrement, 60.0);
  CHECK(i.att_max_rad < 5e-6);  // measured 1.2e-6 rad
  // Sculling under coning: the rotating gravity in the body frame needs the second-order rotation term
  // Δθ×(Δθ×Δv)/6 of the increment path (without it: 0.116 m; with it: measured 3.2e-4 m).
  CHECK(i.pos_max_m < 1.5e-3);
  const StrapdownErrors f = runCheck<float>("coning rate float", m, ImuKind::kRate, 60.0);
  CHECK(f.att_max_rad < 3e-3);

  // Ablation: q ⊗ Exp(Δθ_k) from the same increments, without the coning term.
  const SyntheticImu imu(m, k100Hz, ImuKind::kIncrement, kG);
  Eigen::Quaterniond q = imu.truth(0).q_nb;
  for (std::int64_t k = 1; k <= 6000; ++k) {
    const auto a = imu.sample(k).dtheta_b_rad;
    q = (q * irbnav::core::expQuat<double>(Eigen::Vector3d(a[0], a[1], a[2]))).normalized();
  }
  const double naive = irbnav::core::angleBetween<double>(q, imu.truth(6000).q_nb);
  if (std::getenv("IRBNAV_TEST_VERBOSE") != nullptr) std::printf("\n  coning without correction: %.3e rad", naive);
  CHECK(naive > 10.0 * i.att_final_rad);
}

TEST(Strapdown, HandheldWalkFloatTracksDouble) {
  // A walk with swinging attitude, 60 s. Against the truth, both scalars are limited by the linear model
  // of sampled rates (attitude error ~Δt²ω̈/12, times g; measured 1.6 cm double, 2.0 cm float). Run in
  // lockstep on the same samples, float must stay close to double.
  const SyntheticMotion m = SyntheticMotion::handheldWalk();
  const StrapdownErrors d = runCheck<double>("walk 60 s double", m, ImuKind::kRate, 60.0);
  const StrapdownErrors f = runCheck<float>("walk 60 s float", m, ImuKind::kRate, 60.0);
  CHECK(d.pos_max_m < 0.05);
  CHECK(d.att_max_rad < 1e-5);
  CHECK(f.pos_max_m < 0.06);
  CHECK(f.att_max_rad < 3e-5);
  const StrapdownErrors di = runCheck<double>("walk 60 s incr double", m, ImuKind::kIncrement, 60.0);
  CHECK(di.pos_max_m < 2e-4);   // measured 5.6e-5 m: exact increments avoid the sampled-rate limit
  CHECK(di.att_max_rad < 1e-8);  // measured 3.0e-9 rad

  const SyntheticImu imu(m, k100Hz, ImuKind::kRate, kG);
  const irbnav::core::MotionTruth t0 = imu.truth(0);
  NavState<double> sd0{0, t0.q_nb, t0.v_n_mps, t0.p_n_m};
  NavState<float> sf0{0, t0.q_nb.cast<float>(), t0.v_n_mps.cast<float>(), t0.p_n_m.cast<float>()};
  Strapdown<double> sd;
  Strapdown<float> sf;
  sd.reset(sd0);
  sf.reset(sf0);
  double max_dp = 0.0;
  double max_da = 0.0;
  for (std::int64_t k = 0; k <= 6000; ++k) {
    sd.step(imu.sample(k));
    sf.step(imu.sample(k));
    max_dp = std::max(max_dp, (sf.state().p_n_m.cast<double>() - sd.state().p_n_m).norm());
    max_da = std::max(max_da, irbnav::core::angleBetween<double>(sf.state().q_nb.cast<double>(), sd.state().q_nb));
  }
  if (std::getenv("IRBNAV_TEST_VERBOSE") != nullptr) {
    std::printf("\n  walk float vs double: %.3e m, %.3e rad", max_dp, max_da);
  }
  CHECK(max_dp < 0.02);   // measured 6.0e-3 m
  CHECK(max_da < 3e-5);   // measured 7.1e-6 rad
}

TEST(Strapdown, BiasAndDriftAreSubtracted) {
  // Samples carry a known accelerometer bias and gyro drift; with matching corrections the result equals
  // the clean run's, and without them it is metres off.
  const SyntheticImu clean(SyntheticMotion::handheldWalk(), k100Hz, ImuKind::kRate, kG);
  const Eigen::Vector3d ba(0.05, -0.03, 0.02);
  const Eigen::Vector3d bg(0.01, -0.02, 0.005);
  auto biased = [&](std::int64_t k) {
    irbnav::hal::ImuSample s = clean.sample(k);
    for (unsigned i = 0; i < 3; ++i) {
      s.f_b_mps2[i] += ba[i];
      s.omega_b_radps[i] += bg[i];
    }
    return s;
  };
  const NavState<double> s0{0, clean.truth(0).q_nb, clean.truth(0).v_n_mps, clean.truth(0).p_n_m};
  Strapdown<double> ref;
  Strapdown<double> corrected;
  Strapdown<double> uncorrected;
  ref.reset(s0);
  corrected.reset(s0);
  uncorrected.reset(s0);
  corrected.setCorrections({ba, bg});
  for (std::int64_t k = 0; k <= 1000; ++k) {
    ref.step(clean.sample(k));
    corrected.step(biased(k));
    uncorrected.step(biased(k));
  }
  DOUBLES_EQUAL(0.0, (corrected.state().p_n_m - ref.state().p_n_m).norm(), 1e-9);
  DOUBLES_EQUAL(0.0, irbnav::core::angleBetween<double>(corrected.state().q_nb, ref.state().q_nb), 1e-12);
  CHECK((uncorrected.state().p_n_m - ref.state().p_n_m).norm() > 1.0);
}

TEST(Strapdown, SplittingAnIntervalKeepsTheAccuracy) {
  // stepTo() a time between two samples, then step(): the same linear rate model, integrated in two
  // pieces. The pieces' coning and sculling terms are not additive, so the two runs differ at the model's
  // truncation order (measured 2.2e-8 m after 200 splits), and the split run is as close to the truth as
  // the whole-step run. This is what rewinding to a fix's capture time relies on.
  const SyntheticImu imu(SyntheticMotion::handheldWalk(), k100Hz, ImuKind::kRate, kG);
  const NavState<double> s0{0, imu.truth(0).q_nb, imu.truth(0).v_n_mps, imu.truth(0).p_n_m};
  Strapdown<double> whole;
  Strapdown<double> split;
  whole.reset(s0);
  split.reset(s0);
  for (std::int64_t k = 0; k <= 200; ++k) {
    whole.step(imu.sample(k));
    if (k > 0) CHECK(split.stepTo(imu.sample(k), imu.timeOf(k) - 3'700) == irbnav::hal::Status::kOk);
    split.step(imu.sample(k));
  }
  CHECK_EQUAL(whole.state().t_us, split.state().t_us);
  DOUBLES_EQUAL(0.0, (whole.state().p_n_m - split.state().p_n_m).norm(), 1e-7);
  DOUBLES_EQUAL(0.0, (whole.state().v_n_mps - split.state().v_n_mps).norm(), 1e-7);
  DOUBLES_EQUAL(0.0, irbnav::core::angleBetween<double>(whole.state().q_nb, split.state().q_nb), 1e-9);
  const double e_whole = (whole.state().p_n_m - imu.truth(200).p_n_m).norm();
  const double e_split = (split.state().p_n_m - imu.truth(200).p_n_m).norm();
  CHECK(e_split < 1.5 * e_whole + 1e-9);
}

TEST(Strapdown, ResetBetweenSamplesInterpolates) {
  // Reset to the truth at a time between two samples, then continue: the error stays at the level of an
  // uninterrupted run (the remembered sample is kept and interpolated).
  const SyntheticImu imu(SyntheticMotion::circle(5.0, 1.0), k100Hz, ImuKind::kRate, kG);
  Strapdown<double> sd;
  const irbnav::core::MotionTruth t0 = imu.truth(0);
  sd.reset({0, t0.q_nb, t0.v_n_mps, t0.p_n_m});
  for (std::int64_t k = 0; k <= 100; ++k) sd.step(imu.sample(k));
  const irbnav::hal::TimeUs t_mid = imu.timeOf(100) + 4'000;
  const irbnav::core::MotionTruth tm = imu.motion().at(irbnav::hal::durationToSeconds(t_mid), kG);
  sd.reset({t_mid, tm.q_nb, tm.v_n_mps, tm.p_n_m});
  for (std::int64_t k = 101; k <= 300; ++k) CHECK(sd.step(imu.sample(k)) == irbnav::hal::Status::kOk);
  DOUBLES_EQUAL(0.0, (sd.state().p_n_m - imu.truth(300).p_n_m).norm(), 1e-7);
}
