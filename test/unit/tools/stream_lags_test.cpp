// estimateStreamLags (tools/nav/stream_lags.hpp) on an analytic walk: a hand-held sway in position and a
// heading that turns back and forth, the reference at 60 Hz, the IMU at 100 Hz with its accelerometer and
// gyroscope each stamped late by a known lag, with noise. The lags must come back to the millisecond; a
// stream that holds no motion, a reference too short, and a lag outside the search are refused with reasons.
#include <cmath>
#include <random>
#include <vector>

#include "irbnav/tools/stream_lags.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::hal::ImuSample;
using irbnav::hal::TimeUs;
using irbnav::tools::ReferencePose;

namespace {

constexpr double kG = 9.80665;

// Position (m), its second derivative, heading (rad) and its rate, at t seconds.
struct Motion {
  Eigen::Vector3d p, a;
  double psi, psi_dot;
};

Motion motion(double t) {
  Motion m;
  const double w1 = 2.0 * M_PI * 1.8, w2 = 2.0 * M_PI * 0.7, w3 = 2.0 * M_PI * 0.23, w4 = 2.0 * M_PI * 1.1;
  m.p = Eigen::Vector3d(0.4 * std::sin(w2 * t) + 0.05 * std::sin(w1 * t), 0.3 * std::cos(w3 * t),
                        0.03 * std::sin(w1 * t + 0.4));
  m.a = Eigen::Vector3d(-0.4 * w2 * w2 * std::sin(w2 * t) - 0.05 * w1 * w1 * std::sin(w1 * t),
                        -0.3 * w3 * w3 * std::cos(w3 * t), -0.03 * w1 * w1 * std::sin(w1 * t + 0.4));
  m.psi = 1.2 * std::sin(w3 * t) + 0.25 * std::sin(w4 * t);
  m.psi_dot = 1.2 * w3 * std::cos(w3 * t) + 0.25 * w4 * std::cos(w4 * t);
  return m;
}

Eigen::Quaterniond heading(double psi) { return Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ())); }

std::vector<ReferencePose> reference(double seconds) {
  std::vector<ReferencePose> ref;
  for (int k = 0; k * (1.0 / 60.0) <= seconds; ++k) {
    const double t = k / 60.0;
    const Motion m = motion(t);
    ref.push_back({static_cast<TimeUs>(std::llround(t * 1e6)), m.p, heading(m.psi)});
  }
  return ref;
}

// Stamped every 10 ms; the accelerometer reading stamped s was true at s - accel_lag, the gyro's at s - gyro_lag.
std::vector<ImuSample> imu(double seconds, double accel_lag_s, double gyro_lag_s, double noise) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<ImuSample> out;
  for (int i = 0; i * 0.01 <= seconds; ++i) {
    const double s = i * 0.01;
    const Motion ma = motion(s - accel_lag_s), mg = motion(s - gyro_lag_s);
    const Eigen::Vector3d f_b =
        heading(ma.psi).conjugate() * (ma.a + Eigen::Vector3d(0.0, 0.0, kG));  // f = a - g, g_n = (0, 0, -g)
    ImuSample x;
    x.t_meas_us = static_cast<TimeUs>(std::llround(s * 1e6));
    for (std::size_t c = 0; c < 3; ++c) x.f_b_mps2[c] = f_b[static_cast<Eigen::Index>(c)] + 0.05 * noise * n(rng);
    x.omega_b_radps = {0.01 * noise * n(rng), 0.01 * noise * n(rng), mg.psi_dot + 0.01 * noise * n(rng)};
    out.push_back(x);
  }
  return out;
}

}  // namespace

TEST_GROUP(StreamLags){};

TEST(StreamLags, EachStreamsLagComesBackToTheMillisecond) {
  const auto lags = irbnav::tools::estimateStreamLags(imu(60.0, 0.018, 0.031, 1.0), reference(60.0));
  CHECK_TEXT(lags.accel.ok, lags.accel.why.c_str());
  CHECK_TEXT(lags.gyro.ok, lags.gyro.why.c_str());
  CHECK(std::abs(lags.accel.lag_us - 18'000) <= 1'000);
  CHECK(std::abs(lags.gyro.lag_us - 31'000) <= 1'000);
  CHECK(lags.accel.r > lags.accel.r_at_zero);
  CHECK(lags.gyro.r > 0.95);
  CHECK(lags.accel.frames > 3000u);
  STRCMP_CONTAINS("ms (r ", irbnav::tools::describeLag(lags.gyro).c_str());
}

TEST(StreamLags, AnEarlyStreamGivesANegativeLag) {
  const auto lags = irbnav::tools::estimateStreamLags(imu(60.0, -0.012, 0.0, 1.0), reference(60.0));
  CHECK_TEXT(lags.accel.ok, lags.accel.why.c_str());
  CHECK(std::abs(lags.accel.lag_us + 12'000) <= 1'000);
  CHECK(std::abs(lags.gyro.lag_us) <= 1'000);
}

TEST(StreamLags, AStreamWithoutMotionIsRefused) {
  std::vector<ImuSample> still = imu(60.0, 0.0, 0.0, 1.0);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.01);
  for (ImuSample& x : still) x.omega_b_radps = {n(rng), n(rng), n(rng)};  // a gyro that saw nothing
  const auto lags = irbnav::tools::estimateStreamLags(still, reference(60.0));
  CHECK(lags.accel.ok);
  CHECK_FALSE(lags.gyro.ok);
  CHECK(!lags.gyro.why.empty());
}

TEST(StreamLags, TooShortAReferenceAndALagBeyondTheSearchAreRefused) {
  const auto shorter = irbnav::tools::estimateStreamLags(imu(60.0, 0.0, 0.0, 1.0), reference(5.0));
  CHECK_FALSE(shorter.accel.ok);
  STRCMP_CONTAINS("reference frames overlap", shorter.accel.why.c_str());
  irbnav::tools::StreamLagOptions o;
  o.max_lag_us = 20'000;
  const auto beyond = irbnav::tools::estimateStreamLags(imu(60.0, 0.0, 0.060, 0.2), reference(60.0), o);
  CHECK_FALSE(beyond.gyro.ok);
  STRCMP_CONTAINS("edge", beyond.gyro.why.c_str());
}
