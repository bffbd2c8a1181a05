// compareSteps (tools/nav/step_count.hpp) on an analytic walk: a phone bouncing 2 cm at 1.8 steps a second,
// its reference at 60 Hz with two dropouts (the last stretch too short to compare), its accelerometer at
// 100 Hz feeling the same bounce. Every detected step must have its reference bounce, the stretches and the
// settling must be cut as documented, and a walk whose accelerometer bounces at another rate must disagree.
#include "irbnav/tools/step_count.hpp"

#include <cmath>
#include <vector>

#include "CppUTest/TestHarness.h"

using irbnav::hal::ImuSample;
using irbnav::hal::TimeUs;
using irbnav::tools::ReferencePose;

namespace {

constexpr double kCadenceHz = 1.8;
constexpr double kBounceM = 0.02;  // ü peaks at 0.02 (2π 1.8)² = 2.6 m/s²

double height(double t) { return 1.2 + kBounceM * std::sin(2.0 * M_PI * kCadenceHz * t); }
double verticalAccel(double t, double cadence_hz) {
  const double w = 2.0 * M_PI * cadence_hz;
  return -kBounceM * w * w * std::sin(w * t);
}

// 0-10 s, 10.5-20 s, 20.5-23 s at 60 Hz.
std::vector<ReferencePose> reference() {
  std::vector<ReferencePose> ref;
  for (int k = 0; k <= 23 * 60; ++k) {
    const double t = k / 60.0;
    if ((t > 10.0 && t < 10.5) || (t > 20.0 && t < 20.5)) continue;
    ReferencePose p;
    p.t_us = irbnav::hal::secondsToDuration(t);
    p.p_n_m = {0.5 * t, 0.0, height(t)};
    ref.push_back(p);
  }
  return ref;
}

std::vector<ImuSample> accelerometer(double cadence_hz) {
  std::vector<ImuSample> imu;
  for (int k = 0; k <= 2300; ++k) {
    const double t = k * 0.01;
    ImuSample s;
    s.t_meas_us = irbnav::hal::secondsToDuration(t);
    s.f_b_mps2 = {0.0, 0.0, 9.80665 + verticalAccel(t, cadence_hz)};
    imu.push_back(s);
  }
  return imu;
}

}  // namespace

TEST_GROUP(StepCount){};

TEST(StepCount, TheAccelerometersStepsAreTheReferencesBouncesOverItsStretches) {
  const irbnav::tools::StepCountOptions o;
  const std::vector<TimeUs> steps = irbnav::tools::detectSteps(accelerometer(kCadenceHz), o.detector);
  const irbnav::tools::StepComparison c = irbnav::tools::compareSteps(steps, reference(), o);
  CHECK_EQUAL(2u, c.stretches);  // the 2.5 s stretch is too short
  DOUBLES_EQUAL(10.0 - 2.0 + 9.5 - 2.0, c.compared_s, 0.05);
  // 1.8 a second over 15.5 s: 27-28 bounces in each count, each step matched.
  CHECK(c.reference_steps >= 27u && c.reference_steps <= 29u);
  CHECK(c.imu_steps + 1 >= c.reference_steps && c.imu_steps <= c.reference_steps + 1);
  CHECK_EQUAL(c.imu_steps, c.matched);
  DOUBLES_EQUAL(kCadenceHz, c.imu_cadence_hz, 0.1);
  CHECK(c.all_imu_steps >= 40u);  // the whole recording, 23 s
}

TEST(StepCount, AnAccelerometerBouncingAtAnotherRateDisagrees) {
  const irbnav::tools::StepCountOptions o;
  const std::vector<TimeUs> steps = irbnav::tools::detectSteps(accelerometer(1.2), o.detector);
  const irbnav::tools::StepComparison c = irbnav::tools::compareSteps(steps, reference(), o);
  DOUBLES_EQUAL(1.2, c.imu_cadence_hz, 0.1);
  DOUBLES_EQUAL(kCadenceHz, c.reference_cadence_hz, 0.1);
  CHECK(c.matched < c.imu_steps * 3 / 4);
}

TEST(StepCount, AReferenceWithoutAStretchLongEnoughComparesNothing) {
  std::vector<ReferencePose> ref = reference();
  ref.resize(100);  // 1.7 s
  const irbnav::tools::StepCountOptions o;
  const irbnav::tools::StepComparison c =
      irbnav::tools::compareSteps(irbnav::tools::detectSteps(accelerometer(kCadenceHz), o.detector), ref, o);
  CHECK_EQUAL(0u, c.stretches);
  CHECK_EQUAL(0u, c.imu_steps);
  DOUBLES_EQUAL(0.0, c.imu_cadence_hz, 0.0);
}

namespace {

// A walk whose speed follows its cadence: 1.8 steps a second at 0.9 m/s for 10 s, then 1.2 at 0.6 m/s (0.5 m
// a step throughout), the bounce's acceleration 2.6 m/s² in both, sampled as reference() and accelerometer()
// are.
double phaseAt(double t) { return t < 10.0 ? 1.8 * t : 18.0 + 1.2 * (t - 10.0); }
double omegaAt(double t) { return 2.0 * M_PI * (t < 10.0 ? 1.8 : 1.2); }
constexpr double kBounceMps2 = kBounceM * (2.0 * M_PI * kCadenceHz) * (2.0 * M_PI * kCadenceHz);
double eastAt(double t) { return t < 10.0 ? 0.9 * t : 9.0 + 0.6 * (t - 10.0); }

}  // namespace

TEST(StepCount, ASpeedThatFollowsTheCadenceIsToldByItAndAConstantIsNot) {
  std::vector<ReferencePose> ref;
  for (const ReferencePose& p0 : reference()) {
    ReferencePose p = p0;
    const double t = irbnav::hal::durationToSeconds(p.t_us);
    // sin(phase) is 0 at the change: the height stays continuous as the bounce's size changes.
    p.p_n_m = {eastAt(t), 0.0, 1.2 + kBounceMps2 / (omegaAt(t) * omegaAt(t)) * std::sin(2.0 * M_PI * phaseAt(t))};
    ref.push_back(p);
  }
  std::vector<ImuSample> imu = accelerometer(kCadenceHz);
  for (ImuSample& s : imu) {  // ü of that bounce (its phase's rate is piecewise constant)
    const double t = irbnav::hal::durationToSeconds(s.t_meas_us);
    s.f_b_mps2[2] = 9.80665 - kBounceMps2 * std::sin(2.0 * M_PI * phaseAt(t));
  }
  const irbnav::tools::SpeedFromSteps v = irbnav::tools::speedFromSteps(imu, ref, irbnav::tools::StepCountOptions{});
  CHECK(v.points > 25u);
  DOUBLES_EQUAL(0.5, v.step_length_m, 0.03);
  CHECK(v.rms_about_median_mps > 0.1);           // 0.9 and 0.6 m/s: a constant misses by 0.15
  CHECK(v.rms_about_steps_mps < 0.5 * v.rms_about_median_mps);  // the cadence lags the change by a few steps
}
