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
