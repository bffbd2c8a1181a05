// The pedestrian aiding sources one by one: the standstill detector tells a steady specific force from
// steps, the walking speed's window measures the mean velocity of its periods and follows an injected
// correction, the walking direction is learnt in the body frame and measures the velocity across it, and an
// attitude fix forced past the gate resets the attitude instead of a linearised update; the constraints
// follow the carrying mode detected from the samples.
#include "irbnav/core/aid_sources.hpp"

#include <cmath>

#include "irbnav/core/error_state_filter.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::AidId;
using irbnav::core::ErrorStateFilter;
using irbnav::core::FilterConfig;
using irbnav::core::NavState;
using irbnav::core::PedestrianConfig;
using irbnav::core::PedestrianState;
using irbnav::core::RowMeasurement;
using irbnav::core::UpdateOutcome;
using irbnav::hal::ImuSample;

namespace {

ImuSample rateSample(double f_up_mps2) {
  ImuSample s;
  s.f_b_mps2 = {0.0, 0.0, f_up_mps2};
  return s;
}

/// Feeds 2 s of 100 Hz samples whose vertical specific force is g + wiggle(k); true if standing at the end.
template <typename F>
bool standsAfter(F wiggle) {
  PedestrianConfig pc;
  pc.standstill = true;
  PedestrianState<double> ped;
  for (int k = 0; k < 200; ++k) irbnav::core::pedestrianDue(ped, rateSample(9.81 + wiggle(k)), 10'000, pc);
  return irbnav::core::standing(ped, pc);
}

}  // namespace

TEST_GROUP(AidSources){};

TEST(AidSources, StandstillIsASteadySpecificForceAndStepsAreNot) {
  // A hand-held phone of a standing walker: a few cm/s² of tremor.
  CHECK_TRUE(standsAfter([](int k) { return 0.05 * std::sin(0.7 * k); }));
  // Steps at 2 Hz, ±2 m/s² on the vertical specific force.
  CHECK_FALSE(standsAfter([](int k) { return 2.0 * std::sin(2.0 * M_PI * 2.0 * 0.01 * k); }));
  PedestrianConfig off;
  PedestrianState<double> ped;
  for (int k = 0; k < 200; ++k) irbnav::core::pedestrianDue(ped, rateSample(9.81), 10'000, off);
  CHECK_FALSE(irbnav::core::standing(ped, off));  // standstill off: never
}

TEST(AidSources, TheSpeedWindowMeasuresTheMeanVelocityOfItsPeriods) {
  PedestrianConfig pc;
  pc.walking_speed = true;
  pc.speed_window_us = 1'000'000;
  CHECK_EQUAL(4, irbnav::core::speedWindowSlots(pc));
  PedestrianState<double> ped;
  ped.speed_samples = 3;
  ped.walking_speed_mps = 1.3;
  NavState<double> x;
  x.v_n_mps = Eigen::Vector3d(0.0, 5.0, 0.0);  // the instantaneous velocity, which the window ignores
  RowMeasurement<double> m;
  for (int k = 0; k < 100; ++k) {
    CHECK_FALSE(irbnav::core::walkingSpeedMeasurement(x, ped, pc, m));  // until the window fills
    irbnav::core::addTravel<double>(ped, Eigen::Vector3d(0.01, 0.0, 0.02), pc);  // 1 m/s east
    irbnav::core::pedestrianDue(ped, rateSample(9.81), 10'000, pc);
  }
  CHECK_TRUE(irbnav::core::walkingSpeedMeasurement(x, ped, pc, m));
  DOUBLES_EQUAL(1.0, m.h(3), 1e-12);
  DOUBLES_EQUAL(0.0, m.h(4), 1e-12);
  DOUBLES_EQUAL(0.3, m.r, 1e-9);
  // A velocity correction of +0.5 m/s east is taken to have held over the whole window.
  irbnav::core::correctTravel<double>(ped, Eigen::Vector3d(0.5, 0.0, 0.0), pc);
  CHECK_TRUE(irbnav::core::walkingSpeedMeasurement(x, ped, pc, m));
  DOUBLES_EQUAL(-0.2, m.r, 1e-9);
  // Without a window the instantaneous velocity is measured.
  pc.speed_window_us = 0;
  CHECK_TRUE(irbnav::core::walkingSpeedMeasurement(x, ped, pc, m));
  DOUBLES_EQUAL(1.0, m.h(4), 1e-12);
  DOUBLES_EQUAL(1.3 - 5.0, m.r, 1e-12);
}

TEST(AidSources, TheWalkingDirectionIsLearntInTheBodyFrameAndMeasuresTheVelocityAcrossIt) {
  PedestrianConfig pc;
  pc.walking_direction = true;
  pc.speed_window_us = 0;
  PedestrianState<double> ped;
  NavState<double> x;
  // The phone turned 90° left (its x axis north) while the walker goes east at 1.2 m/s: the walking
  // direction in the body frame is -y.
  x.q_nb = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()));
  x.v_n_mps = Eigen::Vector3d(1.2, 0.0, 0.0);
  const irbnav::core::Mat15<double> p = irbnav::core::Mat15<double>::Identity() * 0.01;  // σ_v 0.1 m/s
  RowMeasurement<double> m;
  for (int k = 0; k < 3; ++k) {
    CHECK_FALSE(irbnav::core::walkingDirectionMeasurement(x, ped, pc, m));  // until 3 fixes taught it
    irbnav::core::learnWalkingDirection(x, p, ped, pc);
  }
  CHECK_EQUAL(3, ped.direction_samples);
  CHECK((ped.walk_dir_b - Eigen::Vector3d(0.0, -1.0, 0.0)).norm() < 1e-12);
  // Not taught by a poor velocity (σ above speed_learning_max_sigma_mps) or by a standing walker.
  irbnav::core::learnWalkingDirection<double>(x, p * 100.0, ped, pc);
  NavState<double> slow = x;
  slow.v_n_mps = Eigen::Vector3d(0.0, 0.2, 0.0);
  irbnav::core::learnWalkingDirection(slow, p, ped, pc);
  CHECK_EQUAL(3, ped.direction_samples);
  // A velocity 0.2 m/s north of the walking direction: measured across it, with the heading's part.
  x.v_n_mps = Eigen::Vector3d(1.0, 0.2, 0.0);
  CHECK_TRUE(irbnav::core::walkingDirectionMeasurement(x, ped, pc, m));
  DOUBLES_EQUAL(-0.2, m.r, 1e-12);
  DOUBLES_EQUAL(0.0, m.h(3), 1e-12);
  DOUBLES_EQUAL(1.0, m.h(4), 1e-12);
  DOUBLES_EQUAL(-1.0, m.h(8), 1e-12);  // a heading error δθ_u turns the direction: -(w · v) / |w|
  DOUBLES_EQUAL(pc.direction_sigma_mps, m.sigma, 0.0);
  // With the window: the direction summed over its periods, and turned with a heading correction.
  pc.speed_window_us = 1'000'000;
  for (int k = 0; k < 100; ++k) {
    CHECK_FALSE(irbnav::core::walkingDirectionMeasurement(x, ped, pc, m));  // until the window fills
    irbnav::core::addTravel<double>(ped, Eigen::Vector3d(0.01, 0.0, 0.0), pc);  // 1 m/s east
    irbnav::core::addHeading<double>(ped, x.q_nb, 0.01, pc);
    irbnav::core::pedestrianDue(ped, rateSample(9.81), 10'000, pc);
  }
  CHECK_TRUE(irbnav::core::walkingDirectionMeasurement(x, ped, pc, m));
  DOUBLES_EQUAL(0.0, m.r, 1e-12);  // the window's mean velocity, east, along the direction
  irbnav::core::correctHeading<double>(ped, 0.1);  // the heading corrected 0.1 rad left
  CHECK_TRUE(irbnav::core::walkingDirectionMeasurement(x, ped, pc, m));
  DOUBLES_EQUAL(std::sin(std::atan(0.1)), m.r, 1e-12);  // now the velocity is 0.1 rad right of it
}

TEST(AidSources, TheConstraintsFollowTheCarryingModeDetectedFromTheSamples) {
  using irbnav::core::CarryingMode;
  PedestrianConfig pc;
  pc.standstill = true;
  pc.walking_speed = true;
  pc.by_mode = {};
  PedestrianState<double> ped;
  // Nothing set by mode: the mode is not even detected, and the base values hold.
  for (int k = 0; k < 500; ++k) irbnav::core::pedestrianDue(ped, rateSample(9.81), 10'000, pc);
  CHECK(ped.carrying.mode == CarryingMode::kUnknown);
  CHECK_FALSE(irbnav::core::modesOn(pc));
  // At the ear (gravity between x and y): once the window is full (4 s), the mode's values replace the base.
  pc.by_mode[1].speed_sigma_mps = 0.0f;  // the walking speed off at the ear
  pc.by_mode[1].standstill_accel_std_mps2 = 0.0f;
  pc.by_mode[0].direction_sigma_mps = 0.25f;  // steady: a value the ear's samples must not pick up
  pc.by_mode[2].direction_sigma_mps = 0.35f;  // swinging: likewise
  CHECK_TRUE(irbnav::core::modesOn(pc));
  ImuSample ear;
  ear.f_b_mps2 = {6.9, 6.4, -2.9};
  PedestrianState<double> at_ear;
  for (int k = 0; k < 400; ++k) irbnav::core::pedestrianDue(at_ear, ear, 10'000, pc);
  CHECK(at_ear.carrying.mode == CarryingMode::kUnknown);  // 3.99 s after the window's first sample
  CHECK_TRUE(irbnav::core::standing(at_ear, pc));          // the base threshold still
  irbnav::core::pedestrianDue(at_ear, ear, 10'000, pc);
  CHECK(at_ear.carrying.mode == CarryingMode::kAtEar);
  CHECK_FALSE(irbnav::core::standing(at_ear, pc));  // the ear's: standstill off
  DOUBLES_EQUAL(0.0, irbnav::core::modeValue(at_ear, pc, &irbnav::core::ModeConstraints::speed_sigma_mps, 0.4), 0.0);
  DOUBLES_EQUAL(0.6, irbnav::core::modeValue(at_ear, pc, &irbnav::core::ModeConstraints::direction_sigma_mps, 0.6),
                0.0);  // the ear leaves the direction to the base
  // The same samples seen by the standalone detector give the same mode at the same sample.
  irbnav::core::CarryingModeDetector<double> d;
  for (int k = 0; k <= 400; ++k) {
    ImuSample s = ear;
    s.t_meas_us = 10'000 * k;
    CHECK((k < 400 ? CarryingMode::kUnknown : CarryingMode::kAtEar) == d.update(s));
  }
  // A gap beyond 0.2 s starts the window again.
  irbnav::core::pedestrianDue(at_ear, ear, 300'000, pc);
  CHECK(at_ear.carrying.mode == CarryingMode::kUnknown);
  CHECK_TRUE(irbnav::core::standing(at_ear, pc));
}

TEST(AidSources, AnAttitudeForcedPastTheGateResetsTheAttitude) {
  FilterConfig cfg;
  ErrorStateFilter<double> f(cfg);
  irbnav::hal::AbsoluteFix fix;
  fix.t_meas_us = 0;
  fix.has_attitude = true;
  fix.sigma_pos_m = 0.3;
  fix.sigma_att_rad = 0.02;
  CHECK(f.initialise(fix) == irbnav::hal::Status::kOk);
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()));
  for (int i = 0; i < cfg.gate_lockout; ++i) CHECK(f.updateAttitude(turned, 0.02).outcome == UpdateOutcome::kGated);
  CHECK(f.updateAttitude(turned, 0.02).outcome == UpdateOutcome::kForced);
  CHECK(f.state().q_nb.angularDistance(turned) < 1e-12);
  CHECK(f.state().p_n_m.isZero());                      // nothing else moved: nothing was injected
  CHECK(f.corrections().accel_bias_b_mps2.isZero());
  CHECK(f.corrections().gyro_drift_b_radps.isZero());
  const irbnav::core::Mat15<double> p = f.covariance();
  const Eigen::Matrix3d att = p.block(6, 6, 3, 3);
  const Eigen::Matrix3d vel = p.block(3, 3, 3, 3);
  CHECK(att.isApprox(Eigen::Matrix3d::Identity() * (0.02 * 0.02)));
  CHECK(vel.isApprox(Eigen::Matrix3d::Identity() * (cfg.init_sigma_vel_mps * cfg.init_sigma_vel_mps)));
  const Eigen::Matrix<double, 3, 15> att_rows = p.middleRows(6, 3);
  CHECK(att_rows.leftCols(6).isZero() && att_rows.rightCols(6).isZero());
  CHECK_EQUAL(1u, f.aidStatus(AidId::kAttitudeFix).forced);
  // Without the reset the forced fix is a linearised update, which leaves the attitude off.
  cfg.attitude_reset_on_lockout = false;
  ErrorStateFilter<double> g(cfg);
  CHECK(g.initialise(fix) == irbnav::hal::Status::kOk);
  for (int i = 0; i <= cfg.gate_lockout; ++i) g.updateAttitude(turned, 0.02);
  CHECK(g.state().q_nb.angularDistance(turned) > 1e-3);
}
