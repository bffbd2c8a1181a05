// The carrying-mode detector on synthetic motions of each kind: steady in front, at the ear, swinging; the
// window's warm-up and restart after a gap; increments as rates; float as double.
#include "irbnav/core/carrying_mode.hpp"

#include <cmath>

#include "CppUTest/TestHarness.h"

using irbnav::core::CarryingMode;
using irbnav::core::CarryingModeDetector;
using irbnav::hal::ImuSample;
using irbnav::hal::TimeUs;

namespace {

constexpr TimeUs kPeriodUs = 10'000;

// Gravity's reaction along `up_b` (a unit vector in the body frame), a 2 Hz step bounce of `bounce` m/s² on
// it, and a rate of `swing_radps` amplitude at 1 Hz about the body z axis.
ImuSample sampleAt(int k, const Eigen::Vector3d& up_b, double bounce, double swing_radps, TimeUs t0_us = 0) {
  const double t = k * 0.01;
  ImuSample s;
  s.t_meas_us = t0_us + k * kPeriodUs;
  const Eigen::Vector3d f = up_b.normalized() * (9.81 + bounce * std::sin(2.0 * M_PI * 2.0 * t));
  s.f_b_mps2 = {f.x(), f.y(), f.z()};
  s.omega_b_radps = {0.1 * std::sin(2.0 * M_PI * 0.3 * t), 0.05, swing_radps * std::sin(2.0 * M_PI * t)};
  return s;
}

template <typename S>
CarryingMode runFor(CarryingModeDetector<S>& d, int samples, const Eigen::Vector3d& up_b, double bounce,
                    double swing_radps) {
  CarryingMode m = CarryingMode::kUnknown;
  for (int k = 0; k < samples; ++k) m = d.update(sampleAt(k, up_b, bounce, swing_radps));
  return m;
}

}  // namespace

TEST_GROUP(CarryingMode){};

TEST(CarryingMode, EachWayOfCarryingIsRecognised) {
  {
    CarryingModeDetector<double> texting;  // screen up, tilted towards the user
    CHECK(runFor(texting, 600, {0.0, 0.3, 1.0}, 0.8, 0.3) == CarryingMode::kSteady);
  }
  {
    CarryingModeDetector<double> ar;  // upright in landscape, in front of the eyes
    CHECK(runFor(ar, 600, {1.0, 0.1, 0.2}, 0.5, 0.3) == CarryingMode::kSteady);
  }
  {
    CarryingModeDetector<double> phoning;  // along the cheek: gravity between x and y
    CHECK(runFor(phoning, 600, {0.7, 0.65, -0.3}, 1.0, 0.8) == CarryingMode::kAtEar);
  }
  {
    CarryingModeDetector<double> swinging;  // 3 rad/s of swing: an rms of 2.1 rad/s
    CHECK(runFor(swinging, 600, {1.0, 0.1, 0.0}, 1.0, 3.0) == CarryingMode::kSwinging);
    DOUBLES_EQUAL(3.0 / std::sqrt(2.0), swinging.gyroRmsRadps(), 0.15);
  }
  {
    CarryingModeDetector<double> bouncing;  // the arm's centripetal force: |f| swinging by 3 m/s² rms
    CHECK(runFor(bouncing, 600, {0.0, 0.3, 1.0}, 4.2, 0.3) == CarryingMode::kSwinging);
    DOUBLES_EQUAL(4.2 / std::sqrt(2.0), bouncing.accelStdMps2(), 0.2);
  }
}

TEST(CarryingMode, NothingIsSaidUntilTheWindowIsFullOrAfterAGap) {
  CarryingModeDetector<double> d;
  const Eigen::Vector3d up{0.0, 0.3, 1.0};
  for (int k = 0; k < 399; ++k) CHECK(d.update(sampleAt(k, up, 0.5, 0.2)) == CarryingMode::kUnknown);  // < 2 τ
  CHECK(d.update(sampleAt(400, up, 0.5, 0.2)) == CarryingMode::kSteady);
  // 0.5 s without samples: the window starts again.
  CHECK(d.update(sampleAt(450, up, 0.5, 0.2)) == CarryingMode::kUnknown);
  CHECK(d.update(sampleAt(451, up, 0.5, 0.2)) == CarryingMode::kUnknown);
  // A sample that is not after the previous one, or not finite, changes nothing.
  ImuSample old = sampleAt(10, up, 0.5, 0.2);
  const double rms = d.gyroRmsRadps();
  d.update(old);
  ImuSample bad = sampleAt(452, up, 0.5, 0.2);
  bad.f_b_mps2[0] = std::nan("");
  d.update(bad);
  CHECK_EQUAL(rms, d.gyroRmsRadps());
  d.clear();
  CHECK(d.mode() == CarryingMode::kUnknown);
  CHECK(d.forceDirectionB().isZero());
}

TEST(CarryingMode, IncrementsAreReadAsRatesAndFloatFollowsDouble) {
  CarryingModeDetector<double> rates;
  CarryingModeDetector<double> increments;
  CarryingModeDetector<float> single;
  for (int k = 0; k < 600; ++k) {
    const ImuSample s = sampleAt(k, {0.7, 0.65, -0.3}, 1.0, 0.8);
    ImuSample inc = s;
    inc.kind = irbnav::hal::ImuKind::kIncrement;
    inc.dt_us = kPeriodUs;
    for (int i = 0; i < 3; ++i) {
      inc.dv_b_mps[static_cast<std::size_t>(i)] = s.f_b_mps2[static_cast<std::size_t>(i)] * 0.01;
      inc.dtheta_b_rad[static_cast<std::size_t>(i)] = s.omega_b_radps[static_cast<std::size_t>(i)] * 0.01;
    }
    rates.update(s);
    increments.update(inc);
    single.update(s);
  }
  CHECK(rates.mode() == CarryingMode::kAtEar);
  CHECK(increments.mode() == CarryingMode::kAtEar);
  CHECK(single.mode() == CarryingMode::kAtEar);
  DOUBLES_EQUAL(rates.gyroRmsRadps(), increments.gyroRmsRadps(), 1e-9);
  DOUBLES_EQUAL(rates.accelStdMps2(), static_cast<double>(single.accelStdMps2()), 1e-3);
  STRCMP_EQUAL("at-ear", irbnav::core::carryingModeName(rates.mode()));
}
