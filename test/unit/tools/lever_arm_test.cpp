// estimateLeverArm (tools/nav/lever_arm.hpp) on an analytic walk: a reference point that sways and turns about
// all three axes at 60 Hz, the IMU at 100 Hz at a known lever arm from it, with a constant accelerometer bias
// and noise. The lever arm must come back to a few millimetres and the bias with it; a walk that does not
// rotate and one too short are refused with reasons.
#include "irbnav/tools/lever_arm.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "CppUTest/TestHarness.h"

using irbnav::hal::ImuSample;
using irbnav::hal::TimeUs;
using irbnav::tools::ReferencePose;

namespace {

constexpr double kG = 9.80665;
const Eigen::Vector3d kImuFromReferenceB(0.03, -0.08, 0.015);  // the IMU from the reference point, body frame
const Eigen::Vector3d kBias(0.1, -0.2, 0.05);

Eigen::Vector3d position(double t) {
  const double w1 = 2.0 * M_PI * 1.8, w2 = 2.0 * M_PI * 0.7, w3 = 2.0 * M_PI * 0.23;
  return {0.4 * std::sin(w2 * t) + 0.05 * std::sin(w1 * t), 0.3 * std::cos(w3 * t), 0.03 * std::sin(w1 * t + 0.4)};
}

Eigen::Quaterniond attitude(double t, bool rotating) {
  if (!rotating) return Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d phi(0.4 * std::sin(2.0 * M_PI * 0.9 * t), 0.3 * std::sin(2.0 * M_PI * 1.3 * t + 1.0),
                            1.2 * std::sin(2.0 * M_PI * 0.23 * t));
  return Eigen::Quaterniond(Eigen::AngleAxisd(phi.norm(), phi.normalized()));
}

Eigen::Vector3d imuPosition(double t, bool rotating) {
  return position(t) + attitude(t, rotating) * kImuFromReferenceB;
}

std::vector<ReferencePose> reference(double seconds, bool rotating) {
  std::vector<ReferencePose> ref;
  for (int k = 0; k / 60.0 <= seconds; ++k) {
    const double t = k / 60.0;
    ref.push_back({static_cast<TimeUs>(std::llround(t * 1e6)), position(t), attitude(t, rotating)});
  }
  return ref;
}

// Every 10 ms: f_b = R_nbᵀ (a_imu − g_n) + b, a_imu by a fine central difference of the IMU's position.
std::vector<ImuSample> imu(double seconds, bool rotating, double noise) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<ImuSample> out;
  const double h = 1e-3;
  for (int i = 0; i * 0.01 <= seconds; ++i) {
    const double t = i * 0.01;
    const Eigen::Vector3d a =
        (imuPosition(t + h, rotating) - 2.0 * imuPosition(t, rotating) + imuPosition(t - h, rotating)) / (h * h);
    const Eigen::Vector3d f_b = attitude(t, rotating).conjugate() * (a + Eigen::Vector3d(0.0, 0.0, kG)) + kBias;
    ImuSample x;
    x.t_meas_us = static_cast<TimeUs>(std::llround(t * 1e6));
    for (std::size_t c = 0; c < 3; ++c) x.f_b_mps2[c] = f_b[static_cast<Eigen::Index>(c)] + noise * n(rng);
    out.push_back(x);
  }
  return out;
}

}  // namespace

TEST_GROUP(LeverArm){};

TEST(LeverArm, ComesBackToMillimetresWithTheBias) {
  const auto e = irbnav::tools::estimateLeverArm(imu(60.0, true, 0.05), reference(60.0, true));
  CHECK_TEXT(e.ok, e.why.c_str());
  // The tool reports the reference point from the IMU: the opposite of the IMU from the reference point.
  CHECK((e.reference_from_imu_b_m + kImuFromReferenceB).cwiseAbs().maxCoeff() < 0.003);
  CHECK((e.accel_bias_b_mps2 - kBias).cwiseAbs().maxCoeff() < 0.02);
  CHECK(e.rms_with_mps2 < e.rms_without_mps2);
  CHECK(e.std_error_m.maxCoeff() > 0.0);
  CHECK(e.std_error_m.maxCoeff() < 0.005);
  CHECK(e.frames > 3000);
}

TEST(LeverArm, AWalkThatDoesNotRotateIsRefused) {
  const auto e = irbnav::tools::estimateLeverArm(imu(60.0, false, 0.05), reference(60.0, false));
  CHECK_FALSE(e.ok);
  CHECK_TEXT(e.why.find("rotate") != std::string::npos, e.why.c_str());
}

TEST(LeverArm, AWalkTooShortIsRefused) {
  const auto e = irbnav::tools::estimateLeverArm(imu(5.0, true, 0.05), reference(5.0, true));
  CHECK_FALSE(e.ok);
  CHECK_TEXT(e.why.find("needed") != std::string::npos, e.why.c_str());
}
