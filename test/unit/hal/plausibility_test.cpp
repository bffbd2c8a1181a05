// The plausibility contract (hal/plausibility.hpp): each limit at its edge, each reason, and the order in
// which reasons are given (a NaN is non-finite before it is out of range).
#include "irbnav/hal/plausibility.hpp"

#include <limits>

#include "test_fixes.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::hal::AbsoluteFix;
using irbnav::hal::FixCheck;
using irbnav::hal::FixLimits;
using irbnav::hal::ImuCheck;
using irbnav::hal::ImuKind;
using irbnav::hal::ImuSample;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ImuSample rate(double ax, double gz) {
  ImuSample s;
  s.t_meas_us = 1'000'000;
  s.f_b_mps2 = {ax, 0.0, 9.81};
  s.omega_b_radps = {0.0, 0.0, gz};
  return s;
}

AbsoluteFix fix() { return irbnav::test::plausibleFix(1'000'000, 2'000'000); }

}  // namespace

TEST_GROUP(Plausibility){};

TEST(Plausibility, ImuRatesAtTheRangeArePlausibleAndBeyondItAreNot) {
  const irbnav::hal::ImuLimits lim = irbnav::hal::kPhoneImuRange;
  CHECK(irbnav::hal::checkImuSample(rate(lim.accel_max_mps2, lim.gyro_max_radps), lim) == ImuCheck::kPlausible);
  CHECK(irbnav::hal::checkImuSample(rate(-lim.accel_max_mps2 * 1.0001, 0.0), lim) == ImuCheck::kAccelBeyondRange);
  CHECK(irbnav::hal::checkImuSample(rate(0.0, -lim.gyro_max_radps * 1.0001), lim) == ImuCheck::kGyroBeyondRange);
  CHECK(irbnav::hal::checkImuSample(rate(1e6, 0.0), lim) == ImuCheck::kAccelBeyondRange);
  CHECK(irbnav::hal::checkImuSample(rate(1e300, 0.0), lim) == ImuCheck::kAccelBeyondRange);
  CHECK(irbnav::hal::checkImuSample(rate(kNan, 0.0), lim) == ImuCheck::kNonFinite);
  CHECK(irbnav::hal::checkImuSample(rate(0.0, kInf), lim) == ImuCheck::kNonFinite);
  const irbnav::hal::ImuLimits wide = irbnav::hal::withMargin(lim, 1.1);
  CHECK(irbnav::hal::checkImuSample(rate(lim.accel_max_mps2 * 1.05, 0.0), wide) == ImuCheck::kPlausible);
  STRCMP_EQUAL("accel-beyond-range", irbnav::hal::imuCheckName(ImuCheck::kAccelBeyondRange));
}

TEST(Plausibility, ImuIncrementsAreJudgedOverTheirInterval) {
  const irbnav::hal::ImuLimits lim = irbnav::hal::kGx3ImuRange;
  ImuSample s;
  s.t_meas_us = 10'000;
  s.kind = ImuKind::kIncrement;
  s.dt_us = 10'000;
  s.dv_b_mps = {lim.accel_max_mps2 * 0.01, 0.0, 0.0};
  s.dtheta_b_rad = {0.0, lim.gyro_max_radps * 0.01, 0.0};
  CHECK(irbnav::hal::checkImuSample(s, lim) == ImuCheck::kPlausible);
  s.dv_b_mps[0] *= 1.001;
  CHECK(irbnav::hal::checkImuSample(s, lim) == ImuCheck::kAccelBeyondRange);
  s.dt_us = 0;
  CHECK(irbnav::hal::checkImuSample(s, lim) == ImuCheck::kBadInterval);
  s.dt_us = irbnav::hal::kMaxIncrementUs + 1;
  CHECK(irbnav::hal::checkImuSample(s, lim) == ImuCheck::kBadInterval);
}

TEST(Plausibility, TimesBeyondTwoToThe52AreOutOfRange) {
  const irbnav::hal::ImuLimits lim = irbnav::hal::kAnyImuRange;
  ImuSample s = rate(0.0, 0.0);
  s.t_meas_us = irbnav::hal::kTimeLimitUs;
  CHECK(irbnav::hal::checkImuSample(s, lim) == ImuCheck::kPlausible);
  s.t_meas_us = -irbnav::hal::kTimeLimitUs - 1;
  CHECK(irbnav::hal::checkImuSample(s, lim) == ImuCheck::kTimeOutOfRange);
  s.t_meas_us = irbnav::hal::kTimeUnknownUs;
  CHECK(irbnav::hal::checkImuSample(s, lim) == ImuCheck::kTimeOutOfRange);
  s.t_meas_us = INT64_MAX;
  CHECK(irbnav::hal::checkImuSample(s, lim) == ImuCheck::kTimeOutOfRange);
  AbsoluteFix f = fix();
  f.t_rx_us = INT64_MAX;
  CHECK(irbnav::hal::checkFix(f, FixLimits{}) == FixCheck::kTimeOutOfRange);
}

TEST(Plausibility, FixesOutsideTheWorkingAreaOrWithAbsurdSigmasAreRefused) {
  const FixLimits lim;
  CHECK(irbnav::hal::checkFix(fix(), lim) == FixCheck::kPlausible);
  AbsoluteFix f = fix();
  f.p_n_m[1] = 100'000.0;
  CHECK(irbnav::hal::checkFix(f, lim) == FixCheck::kPlausible);  // at the edge
  f.p_n_m[1] = 100'000.001;
  CHECK(irbnav::hal::checkFix(f, lim) == FixCheck::kOutsideArea);
  f.p_n_m[1] = 1e300;
  CHECK(irbnav::hal::checkFix(f, lim) == FixCheck::kOutsideArea);
  for (double sigma : {1e-4, 1e3 * 1.001, 1e160, -0.3}) {
    f = fix();
    f.sigma_pos_m = sigma;
    CHECK(irbnav::hal::checkFix(f, lim) == FixCheck::kSigmaOutOfRange);
  }
  f = fix();
  f.sigma_pos_m = 0.0;  // not given
  f.sigma_att_rad = 0.0;
  CHECK(irbnav::hal::checkFix(f, lim) == FixCheck::kPlausible);
  f.sigma_att_rad = 2.0;  // 115°
  CHECK(irbnav::hal::checkFix(f, lim) == FixCheck::kSigmaOutOfRange);
  f.has_attitude = false;  // a position-only fix's attitude σ is not looked at
  CHECK(irbnav::hal::checkFix(f, lim) == FixCheck::kPlausible);
}

TEST(Plausibility, QuaternionsWithinTheToleranceAreUnitAndNonFiniteOnesAreNot) {
  AbsoluteFix f = fix();
  f.q_nb = {1.0 + 0.9e-2, 0.0, 0.0, 0.0};
  CHECK(irbnav::hal::checkFix(f, FixLimits{}) == FixCheck::kPlausible);
  f.q_nb = {1.0 + 1.1e-2, 0.0, 0.0, 0.0};
  CHECK(irbnav::hal::checkFix(f, FixLimits{}) == FixCheck::kBadQuaternion);
  f.q_nb = {kNan, 0.0, 0.0, 0.0};
  CHECK(irbnav::hal::checkFix(f, FixLimits{}) == FixCheck::kNonFinite);
  double n = 0.0;
  CHECK_FALSE(irbnav::hal::isUnitQuaternion({kInf, 0.0, 0.0, 0.0}, &n));
  CHECK(irbnav::hal::isUnitQuaternion({0.6, 0.8, 0.0, 0.0}, &n));
  DOUBLES_EQUAL(1.0, n, 1e-15);
}
