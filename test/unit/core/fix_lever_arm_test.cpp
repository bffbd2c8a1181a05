// The fixes' lever arm (FilterConfig::fix_lever_arm_b_m): a fix measures p_n + R_nb l_b. The first fix puts the
// IMU at the fix less R_nb l_b and the filter reports the fix's point back; on a turning walk whose fixes are
// those of a point 32 cm from the IMU, the filter with the lever arm follows that point to 3 mm rms, and
// without it is off by the arm's turning between the fixes (16 mm), in double and in float.
#include <cmath>

#include "irbnav/core/error_state_filter.hpp"

#include "nav_scenario.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::ErrorStateFilter;
using irbnav::core::FilterConfig;
using irbnav::hal::AbsoluteFix;
using irbnav::test::Scenario;
using irbnav::test::ScenarioSpec;

namespace {

const Eigen::Vector3d kLeverB(0.3, -0.1, 0.05);  // the fixes' point from the IMU, body frame

FilterConfig withLever(bool on) {
  FilterConfig c;
  if (on) c.fix_lever_arm_b_m = {0.3f, -0.1f, 0.05f};
  return c;
}

template <typename S>
irbnav::core::Quat<S> quatOf(const AbsoluteFix& f) {
  return irbnav::core::Quat<S>(static_cast<S>(f.q_nb[0]), static_cast<S>(f.q_nb[1]), static_cast<S>(f.q_nb[2]),
                               static_cast<S>(f.q_nb[3]));
}

/// The rms horizontal distance, over every sample after the first 5 s, between the filter's reported point and
/// the fixes' true point, with exact fixes every second of the lever arm's point.
template <typename S>
double rmsReferenceErrorM(bool lever_on) {
  ScenarioSpec spec;
  spec.motion = irbnav::core::SyntheticMotion::courtyardWalk();
  spec.duration_s = 40.0;
  Scenario sc(spec);
  for (AbsoluteFix& f : sc.fixes()) {
    const Eigen::Vector3d p = sc.truthAt(f.t_meas_us).p_n_m + sc.truthAt(f.t_meas_us).q_nb * kLeverB;
    for (int a = 0; a < 3; ++a) f.p_n_m[static_cast<std::size_t>(a)] = p(a);
  }
  ErrorStateFilter<S> filter(withLever(lever_on));
  const auto& imu = sc.samples();
  std::size_t next = 0;
  double sum2 = 0.0;
  int n = 0;
  filter.primeSample(imu[0]);
  for (std::size_t k = 1; k < imu.size(); ++k) {
    filter.predict(imu[k]);
    while (next < sc.fixes().size() && sc.fixes()[next].t_meas_us == imu[k].t_meas_us) {
      const AbsoluteFix& f = sc.fixes()[next++];
      if (!filter.initialised()) {
        CHECK(filter.initialise(f) == irbnav::hal::Status::kOk);
        continue;
      }
      filter.updatePosition(irbnav::core::toVec3<S>(f.p_n_m), f.sigma_pos_m);
      filter.updateAttitude(quatOf<S>(f), f.sigma_att_rad);
    }
    if (!filter.initialised() || imu[k].t_meas_us < 5'000'000) continue;
    const irbnav::core::MotionTruth tr = sc.truthAt(imu[k].t_meas_us);
    const Eigen::Vector3d want = tr.p_n_m + tr.q_nb * kLeverB;
    sum2 += (filter.referencePositionN().template cast<double>() - want).template head<2>().squaredNorm();
    ++n;
  }
  CHECK(n > 3000);
  return std::sqrt(sum2 / n);
}

}  // namespace

TEST_GROUP(FixLeverArm){};

TEST(FixLeverArm, TheFirstFixPutsTheImuAtTheFixLessTheArmAndTheFixPointIsReported) {
  AbsoluteFix f;
  f.t_meas_us = 1'000'000;
  f.p_n_m = {1.0, 2.0, 3.0};
  f.has_attitude = true;
  f.q_nb = {std::cos(M_PI / 4), 0.0, 0.0, std::sin(M_PI / 4)};  // yaw 90°: body x is north
  ErrorStateFilter<double> filter(withLever(true));
  CHECK(filter.initialise(f) == irbnav::hal::Status::kOk);
  const Eigen::Vector3d arm_n = filter.state().q_nb * kLeverB.cast<float>().cast<double>();
  CHECK((filter.state().p_n_m - (Eigen::Vector3d(1.0, 2.0, 3.0) - arm_n)).norm() < 1e-6);
  CHECK((filter.referencePositionN() - Eigen::Vector3d(1.0, 2.0, 3.0)).norm() < 1e-6);
  DOUBLES_EQUAL(0.1, arm_n.x(), 1e-7);  // body y (−0.1) points west under a yaw of 90°
  DOUBLES_EQUAL(0.3, arm_n.y(), 1e-7);
}

TEST(FixLeverArm, ZeroIsTheImusOwnPoint) {
  AbsoluteFix f;
  f.p_n_m = {1.0, 2.0, 3.0};
  f.has_attitude = true;
  ErrorStateFilter<double> filter;
  CHECK(filter.initialise(f) == irbnav::hal::Status::kOk);
  CHECK(filter.referencePositionN() == filter.state().p_n_m);
}

TEST(FixLeverArm, WithTheArmTheFilterFollowsTheFixesPointDouble) {
  const double with = rmsReferenceErrorM<double>(true), without = rmsReferenceErrorM<double>(false);
  CHECK_TEXT(with < 0.006, std::to_string(with).c_str());
  CHECK_TEXT(without > 3.0 * with, std::to_string(without).c_str());
}

TEST(FixLeverArm, WithTheArmTheFilterFollowsTheFixesPointFloat) {
  const double with = rmsReferenceErrorM<float>(true), without = rmsReferenceErrorM<float>(false);
  CHECK_TEXT(with < 0.006, std::to_string(with).c_str());
  CHECK_TEXT(without > 3.0 * with, std::to_string(without).c_str());
}
