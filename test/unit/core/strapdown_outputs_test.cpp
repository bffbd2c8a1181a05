// The strapdown's reduced and extended steps (StrapdownOutputs): the attitude-only step gives the full
// step's attitude bit for bit, and the carried bias sensitivity is the exact response of velocity and
// position to an accelerometer bias (the step is affine in it), for rate and increment samples, both
// position integrations, a stop between two samples and an attitude reset mid-run, in double and float.
#include <cstdint>

#include "irbnav/core/strapdown.hpp"
#include "irbnav/core/synthetic_motion.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::BiasSensitivity;
using irbnav::core::NavState;
using irbnav::core::PositionIntegration;
using irbnav::core::Strapdown;
using irbnav::core::StrapdownConfig;
using irbnav::core::StrapdownOutputs;
using irbnav::core::SyntheticImu;
using irbnav::core::SyntheticMotion;
using irbnav::core::Vec3;
using irbnav::hal::ImuKind;

namespace {

constexpr double kG = 9.80665;
constexpr irbnav::hal::DurationUs k100Hz = 10'000;
constexpr std::int64_t kSteps = 300;

// Runs the walk from the truth at sample 1 with accelerometer bias `bias`, stopping once between two
// samples (stepTo) and resetting the attitude there, as the velocity/bias estimator's window does.
template <typename S>
Strapdown<S> run(const SyntheticImu& imu, const StrapdownConfig& cfg, StrapdownOutputs outputs,
                 const Vec3<S>& bias) {
  Strapdown<S> sd(cfg);
  sd.setOutputs(outputs);
  const irbnav::core::MotionTruth t1 = imu.truth(1);
  NavState<S> s0;
  s0.t_us = imu.timeOf(1);
  s0.q_nb = t1.q_nb.cast<S>();
  s0.v_n_mps = t1.v_n_mps.cast<S>();
  s0.p_n_m = t1.p_n_m.cast<S>();
  sd.reset(s0);
  sd.setCorrections({bias, Vec3<S>(S(0.002), S(-0.001), S(0.003))});
  for (std::int64_t k = 1; k <= kSteps; ++k) {
    if (k == kSteps / 2) {
      CHECK(sd.stepTo(imu.sample(k), imu.timeOf(k) - 4'300) == irbnav::hal::Status::kOk);
      NavState<S> s = sd.state();
      s.q_nb = (s.q_nb * Eigen::Quaternion<S>(Eigen::AngleAxis<S>(S(0.05), Vec3<S>::UnitZ()))).normalized();
      sd.reset(s);
    }
    sd.step(imu.sample(k));
  }
  return sd;
}

template <typename S>
void checkSensitivity(ImuKind kind, PositionIntegration position, double tol_rel) {
  const SyntheticImu imu(SyntheticMotion::handheldWalk(), k100Hz, kind, kG);
  StrapdownConfig cfg;
  cfg.position = position;
  const Vec3<S> b0(S(0.03), S(-0.02), S(0.01));
  const Vec3<S> delta(S(0.2), S(0.35), S(-0.15));
  const Strapdown<S> base = run<S>(imu, cfg, StrapdownOutputs::kBiasSensitivity, b0);
  const Strapdown<S> moved = run<S>(imu, cfg, StrapdownOutputs::kFull, Vec3<S>(b0 + delta));
  const BiasSensitivity<S>& j = base.biasSensitivity();
  // Over 3 s, ∂p/∂b ≈ -T²/2 C: the sensitivity is not trivially zero.
  CHECK(j.dp_db.norm() > 3.0);
  CHECK(j.dv_db.norm() > 2.0);
  const Vec3<S> dp = moved.state().p_n_m - base.state().p_n_m;
  const Vec3<S> dv = moved.state().v_n_mps - base.state().v_n_mps;
  DOUBLES_EQUAL(0.0, static_cast<double>((dp - j.dp_db * delta).norm() / dp.norm()), tol_rel);
  DOUBLES_EQUAL(0.0, static_cast<double>((dv - j.dv_db * delta).norm() / dv.norm()), tol_rel);
  // The sensitivity does not change the state it is carried beside.
  const Strapdown<S> plain = run<S>(imu, cfg, StrapdownOutputs::kFull, b0);
  CHECK(plain.state().p_n_m == base.state().p_n_m);
  CHECK(plain.state().v_n_mps == base.state().v_n_mps);
}

template <typename S>
void checkAttitudeOnly(ImuKind kind) {
  const SyntheticImu imu(SyntheticMotion::handheldWalk(), k100Hz, kind, kG);
  const Vec3<S> b0(S(0.03), S(-0.02), S(0.01));
  const Strapdown<S> full = run<S>(imu, StrapdownConfig{}, StrapdownOutputs::kFull, b0);
  const Strapdown<S> att = run<S>(imu, StrapdownConfig{}, StrapdownOutputs::kAttitudeOnly, b0);
  CHECK_EQUAL(full.state().t_us, att.state().t_us);
  CHECK(full.state().q_nb.coeffs() == att.state().q_nb.coeffs());  // the same bits
  CHECK(att.state().p_n_m == imu.truth(1).p_n_m.cast<S>());        // held
  CHECK(full.state().p_n_m != att.state().p_n_m);
}

}  // namespace

TEST_GROUP(StrapdownOutputs){};

TEST(StrapdownOutputs, BiasSensitivityIsExactForRates) {
  checkSensitivity<double>(ImuKind::kRate, PositionIntegration::kPolynomial, 1e-10);
  checkSensitivity<double>(ImuKind::kRate, PositionIntegration::kTrapezoidal, 1e-10);
}

TEST(StrapdownOutputs, BiasSensitivityIsExactForIncrements) {
  checkSensitivity<double>(ImuKind::kIncrement, PositionIntegration::kPolynomial, 1e-10);
  checkSensitivity<double>(ImuKind::kIncrement, PositionIntegration::kTrapezoidal, 1e-10);
}

TEST(StrapdownOutputs, BiasSensitivityInFloat) {
  // Float rounding of a 3 s walk's position (tens of metres) bounds the match, not the model.
  checkSensitivity<float>(ImuKind::kRate, PositionIntegration::kPolynomial, 2e-3);
  checkSensitivity<float>(ImuKind::kIncrement, PositionIntegration::kPolynomial, 2e-3);
}

TEST(StrapdownOutputs, AttitudeOnlyStepsGiveTheFullStepsAttitude) {
  checkAttitudeOnly<double>(ImuKind::kRate);
  checkAttitudeOnly<double>(ImuKind::kIncrement);
  checkAttitudeOnly<float>(ImuKind::kRate);
  checkAttitudeOnly<float>(ImuKind::kIncrement);
}
