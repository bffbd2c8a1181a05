// The step detector on synthetic strikes: the count, the times and the cadence of a walk; a standing
// phone's tremor and a strike's double bounce are no steps; a stop and a gap restart the cadence;
// increments as rates; float as double.
#include "irbnav/core/step_detector.hpp"

#include <cmath>
#include <cstdint>
#include <vector>

#include "CppUTest/TestHarness.h"

using irbnav::core::StepDetector;
using irbnav::hal::ImuSample;
using irbnav::hal::TimeUs;

namespace {

constexpr TimeUs kPeriodUs = 10'000;  // 100 Hz

// A small deterministic noise in [-a, a] (a linear congruential generator: the same on every platform).
double noise(std::uint32_t& state, double a) {
  state = state * 1664525u + 1013904223u;
  return a * (2.0 * (state >> 8) / 16777216.0 - 1.0);
}

// A strike every `step_s` from t = 1 s on: |f| rises by `amp` for 0.15 s (a half sine), optionally followed
// 0.2 s later by a second bounce of `second` × amp; gravity's 9.81 along a tilted axis besides.
ImuSample sampleAt(int k, double step_s, double amp, double second, std::uint32_t& rng, double tremor = 0.05) {
  const double t = k * 0.01;
  double bounce = 0.0;
  if (t >= 1.0 && step_s > 0.0) {
    const double phase = std::fmod(t - 1.0, step_s);
    if (phase < 0.15) bounce = amp * std::sin(M_PI * phase / 0.15);
    if (phase >= 0.2 && phase < 0.35) bounce = second * amp * std::sin(M_PI * (phase - 0.2) / 0.15);
  }
  const double g = 9.81 + bounce + noise(rng, tremor);
  ImuSample s;
  s.t_meas_us = k * kPeriodUs;
  s.f_b_mps2 = {0.6 * g, 0.0, 0.8 * g};
  s.omega_b_radps = {0.1, -0.2, 0.05};
  return s;
}

template <typename S>
std::vector<TimeUs> walk(StepDetector<S>& d, int samples, double step_s, double amp, double second = 0.0,
                         double tremor = 0.05) {
  std::uint32_t rng = 12345u;
  std::vector<TimeUs> steps;
  for (int k = 0; k < samples; ++k) {
    if (d.update(sampleAt(k, step_s, amp, second, rng, tremor))) steps.push_back(d.lastStepUs());
  }
  return steps;
}

}  // namespace

TEST_GROUP(StepDetector){};

TEST(StepDetector, EachStrikeIsOneStepAtItsPeakAndTheCadenceIsTheirRate) {
  StepDetector<double> d;
  const std::vector<TimeUs> steps = walk(d, 2100, 0.55, 2.0);  // 21 s, strikes from 1 s: 37 of them
  CHECK(steps.size() >= 36u && steps.size() <= 37u);
  CHECK_EQUAL(static_cast<std::uint32_t>(steps.size()), d.steps());
  for (std::size_t i = 1; i < steps.size(); ++i) {
    // Each strike peaks 75 ms after it starts; the bounce (50 ms smoothing) peaks a little later.
    const double since_strike_s = std::fmod(steps[i] * 1e-6 - 1.0, 0.55);
    CHECK_TEXT(since_strike_s > 0.07 && since_strike_s < 0.16, "a step is dated at its strike's peak");
  }
  DOUBLES_EQUAL(1.0 / 0.55, d.cadenceHz(2100 * kPeriodUs), 0.01);
}

TEST(StepDetector, ATremorAndADoubleBounceAreNoSteps) {
  {
    StepDetector<double> standing;  // ±0.5 m/s² of tremor, no strikes: below the 0.6 m/s² floor
    CHECK(walk(standing, 3000, 0.0, 0.0, 0.0, 0.5).empty());
    DOUBLES_EQUAL(0.0, standing.cadenceHz(3000 * kPeriodUs), 0.0);
  }
  {
    StepDetector<double> double_bounce;  // a second bounce 0.2 s after each strike, as strong as the strike
    const std::vector<TimeUs> steps = walk(double_bounce, 2100, 0.7, 2.0, 1.0);
    CHECK(steps.size() >= 28u && steps.size() <= 29u);  // one a strike (min_interval_us), not two
    DOUBLES_EQUAL(1.0 / 0.7, double_bounce.cadenceHz(2100 * kPeriodUs), 0.01);
  }
}

TEST(StepDetector, AStopAndAGapRestartTheCadence) {
  StepDetector<double> d;
  std::uint32_t rng = 7u;
  for (int k = 0; k < 1000; ++k) d.update(sampleAt(k, 0.5, 2.0, 0.0, rng));
  DOUBLES_EQUAL(2.0, d.cadenceHz(1000 * kPeriodUs), 0.01);
  const std::uint32_t walked = d.steps();
  for (int k = 1000; k < 1300; ++k) d.update(sampleAt(k, 0.0, 0.0, 0.0, rng));  // standing 3 s
  CHECK_EQUAL(walked, d.steps());
  DOUBLES_EQUAL(0.0, d.cadenceHz(1300 * kPeriodUs), 0.0);
  // Walking on at another cadence: the first interval (over the stop) is not taken, the next ones are.
  for (int k = 1300; k < 2300; ++k) d.update(sampleAt(k, 0.8, 2.0, 0.0, rng));
  DOUBLES_EQUAL(1.25, d.cadenceHz(2300 * kPeriodUs), 0.01);
  // 0.5 s without samples: the window starts again, the cadence is not known until two steps.
  ImuSample after = sampleAt(2350, 0.8, 2.0, 0.0, rng);
  d.update(after);
  DOUBLES_EQUAL(0.0, d.cadenceHz(2350 * kPeriodUs), 0.0);
  // A sample that is not after the previous one, or not finite, changes nothing.
  const std::uint32_t n = d.steps();
  ImuSample bad = sampleAt(2351, 0.8, 2.0, 0.0, rng);
  bad.f_b_mps2[2] = std::nan("");
  CHECK_FALSE(d.update(bad));
  CHECK_FALSE(d.update(after));
  CHECK_EQUAL(n, d.steps());
  d.clear();
  CHECK_EQUAL(0u, d.steps());
  CHECK_EQUAL(irbnav::hal::kTimeUnknownUs, d.lastStepUs());
}

TEST(StepDetector, IncrementsAreReadAsRatesAndFloatFollowsDouble) {
  StepDetector<double> rates;
  StepDetector<double> increments;
  StepDetector<float> single;
  std::uint32_t rng = 99u;
  std::vector<TimeUs> a, b, c;
  for (int k = 0; k < 2000; ++k) {
    const ImuSample s = sampleAt(k, 0.6, 1.5, 0.3, rng);
    ImuSample inc = s;
    inc.kind = irbnav::hal::ImuKind::kIncrement;
    inc.dt_us = kPeriodUs;
    for (std::size_t i = 0; i < 3; ++i) inc.dv_b_mps[i] = s.f_b_mps2[i] * 0.01;
    if (rates.update(s)) a.push_back(rates.lastStepUs());
    if (increments.update(inc)) b.push_back(increments.lastStepUs());
    if (single.update(s)) c.push_back(single.lastStepUs());
  }
  CHECK(a.size() > 25u);
  CHECK(a == b);
  CHECK(a == c);
  DOUBLES_EQUAL(rates.cadenceHz(2000 * kPeriodUs), static_cast<double>(single.cadenceHz(2000 * kPeriodUs)), 1e-4);
}
