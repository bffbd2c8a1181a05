// The synthetic motion is the truth of every strapdown test, so its closed forms are checked against
// numerical derivatives of its own position and attitude (central differences, h = 1e-5 s).
#include "irbnav/core/synthetic_motion.hpp"

#include "irbnav/core/so3.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::MotionTruth;
using irbnav::core::SyntheticImu;
using irbnav::core::SyntheticMotion;

namespace {

constexpr double kG = 9.80665;

void checkDerivatives(const SyntheticMotion& m, double t) {
  const double h = 1e-5;
  const MotionTruth a = m.at(t - h, kG);
  const MotionTruth b = m.at(t + h, kG);
  const MotionTruth c = m.at(t, kG);
  DOUBLES_EQUAL(0.0, ((b.p_n_m - a.p_n_m) / (2 * h) - c.v_n_mps).norm(), 1e-7);
  DOUBLES_EQUAL(0.0, ((b.v_n_mps - a.v_n_mps) / (2 * h) - c.a_n_mps2).norm(), 1e-6);
  // ω_b = Log(q(t-h)ᵀ q(t+h)) / 2h (body-frame rate).
  const Eigen::Vector3d w_fd = irbnav::core::logQuat<double>(a.q_nb.conjugate() * b.q_nb) / (2 * h);
  DOUBLES_EQUAL(0.0, (w_fd - c.omega_b_radps).norm(), 1e-6);
  // Specific force: f_b = C_bn (a_n - g_n).
  const Eigen::Vector3d f_n = c.q_nb * c.f_b_mps2;
  DOUBLES_EQUAL(0.0, (f_n - (c.a_n_mps2 + Eigen::Vector3d(0, 0, kG))).norm(), 1e-12);
}

}  // namespace

TEST_GROUP(SyntheticMotion){};

TEST(SyntheticMotion, HandheldWalkDerivativesAreConsistent) {
  for (double t : {0.0, 1.3, 7.7, 42.0}) checkDerivatives(SyntheticMotion::handheldWalk(), t);
}

TEST(SyntheticMotion, ConingDerivativesAreConsistent) {
  for (double t : {0.0, 0.4, 3.3}) checkDerivatives(SyntheticMotion::coning(0.1, 2 * M_PI), t);
}

TEST(SyntheticMotion, CircleHasClosedFormForceAndRate) {
  const double r = 5.0;
  const double v = 1.0;
  const MotionTruth c = SyntheticMotion::circle(r, v).at(2.0, kG);
  DOUBLES_EQUAL(r, c.p_n_m.head<2>().norm(), 1e-12);
  DOUBLES_EQUAL(v, c.v_n_mps.norm(), 1e-12);
  // Body x forward, y left (towards the centre), z up: f_b = (0, v²/r, g), ω_b = (0, 0, v/r).
  DOUBLES_EQUAL(0.0, (c.f_b_mps2 - Eigen::Vector3d(0, v * v / r, kG)).norm(), 1e-12);
  DOUBLES_EQUAL(0.0, (c.omega_b_radps - Eigen::Vector3d(0, 0, v / r)).norm(), 1e-12);
  checkDerivatives(SyntheticMotion::circle(r, v), 2.0);
}

TEST(SyntheticMotion, StationaryMeasuresOnlyGravity) {
  const MotionTruth c = SyntheticMotion::stationary(0.4, 0.3, -0.6, Eigen::Vector3d(1, 2, 3)).at(10.0, kG);
  DOUBLES_EQUAL(kG, c.f_b_mps2.norm(), 1e-12);
  DOUBLES_EQUAL(0.0, c.omega_b_radps.norm(), 0.0);
  DOUBLES_EQUAL(0.0, c.v_n_mps.norm(), 0.0);
}

TEST(SyntheticMotion, IncrementSamplesIntegrateTheRates) {
  // For constant yaw rate the angle increment is exactly rate × period, and Δv = g Δt along body z.
  const SyntheticImu imu(SyntheticMotion::constantYawRate(0.5), 10'000, irbnav::hal::ImuKind::kIncrement, kG);
  const irbnav::hal::ImuSample s = imu.sample(3);
  CHECK_EQUAL(30'000, s.t_meas_us);
  CHECK_EQUAL(10'000, s.dt_us);
  DOUBLES_EQUAL(0.005, s.dtheta_b_rad[2], 1e-15);
  DOUBLES_EQUAL(kG * 0.01, s.dv_b_mps[2], 1e-14);
  DOUBLES_EQUAL(0.0, s.dtheta_b_rad[0], 1e-15);
}
