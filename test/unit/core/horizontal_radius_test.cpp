#include "irbnav/core/horizontal_radius.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Cholesky>

#include "CppUTest/TestHarness.h"

using irbnav::core::horizontalRadius95;
using irbnav::core::learnRadiusScale;
using irbnav::core::RadiusCalibration;
using irbnav::core::radiusScale;

namespace {

// The probability mass of N(0, diag(s1², s2²)) inside the disc of radius r, independently of the header's
// integral: over x along the major axis, the minor axis's chord probability in closed form (erf), by the
// midpoint rule.
double massInDisc(double s1, double s2, double r) {
  constexpr int kSteps = 20'000;
  const double h = 2.0 * r / kSteps;
  double sum = 0.0;
  for (int i = 0; i < kSteps; ++i) {
    const double x = -r + (i + 0.5) * h;
    const double half_chord = std::sqrt(std::fmax(r * r - x * x, 0.0));
    sum += std::exp(-0.5 * x * x / (s1 * s1)) * std::erf(half_chord / (s2 * std::sqrt(2.0)));
  }
  return sum * h / (s1 * std::sqrt(2.0 * M_PI));
}

}  // namespace

TEST_GROUP(HorizontalRadius){};

TEST(HorizontalRadius, ACircleAndALineGiveTheirClosedForms) {
  // A circle: r = σ √(−2 ln 0.05); a line (one axis certain): the 1-D 95 % quantile, 1.959964 σ.
  DOUBLES_EQUAL(0.5 * std::sqrt(-2.0 * std::log(0.05)), horizontalRadius95(0.25, 0.0, 0.25), 1e-6);
  DOUBLES_EQUAL(2.0 * 1.959964, horizontalRadius95(4.0, 0.0, 0.0), 1e-6);
  DOUBLES_EQUAL(2.0 * 1.959964, horizontalRadius95(0.0, 0.0, 4.0), 1e-6);
}

TEST(HorizontalRadius, NinetyFivePercentOfTheMassIsInsideAtEveryShape) {
  for (int i = 0; i <= 40; ++i) {
    const double k = 0.02 + 0.98 * i / 40.0;  // σ₂/σ₁
    const double r = horizontalRadius95(1.0, 0.0, k * k);
    DOUBLES_EQUAL(0.95, massInDisc(1.0, k, r), 4e-4);
  }
}

TEST(HorizontalRadius, ItDependsOnTheShapeNotOnItsOrientation) {
  const double s1 = 1.5, s2 = 0.4;
  const double ref = horizontalRadius95(s1 * s1, 0.0, s2 * s2);
  for (double a : {0.3, 1.0, 2.0, -0.7}) {
    const double c = std::cos(a), s = std::sin(a);
    const double ee = c * c * s1 * s1 + s * s * s2 * s2;
    const double nn = s * s * s1 * s1 + c * c * s2 * s2;
    const double en = c * s * (s1 * s1 - s2 * s2);
    DOUBLES_EQUAL(ref, horizontalRadius95(ee, en, nn), 1e-9);
  }
  DOUBLES_EQUAL(ref, horizontalRadius95(static_cast<float>(s1 * s1), 0.0f, static_cast<float>(s2 * s2)), 1e-5);
}

TEST(HorizontalRadius, ACovarianceThatIsNotOneGivesNoRadius) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(horizontalRadius95(nan, 0.0, 1.0) < 0.0);
  CHECK(horizontalRadius95(std::numeric_limits<double>::infinity(), 0.0, 1.0) < 0.0);
  CHECK(horizontalRadius95(0.0, 0.0, 0.0) < 0.0);   // no uncertainty at all: not a covariance of a real error
  CHECK(horizontalRadius95(1.0, 2.0, 1.0) < 0.0);   // indefinite
  CHECK(horizontalRadius95(-1.0, 0.0, -1.0) < 0.0);
  CHECK(horizontalRadius95(1.0, 1.0, 1.0) > 0.0);   // singular by rounding only: the line's radius
}

TEST(HorizontalRadius, TheLearntScaleFindsACovarianceThatUnderstatesTheErrorTwice) {
  // Innovations drawn with twice the standard deviation the covariance says: λ → 2 (the mean of ln q is
  // exact for χ²(2), so only the sampling spread remains).
  std::mt19937 gen(7);
  std::normal_distribution<double> z;
  RadiusCalibration<double> cal;
  Eigen::Matrix2d p;
  p << 0.09, 0.02, 0.02, 0.04;
  const Eigen::Matrix2d l = p.llt().matrixL();
  double mean = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector2d r = 2.0 * (l * Eigen::Vector2d(z(gen), z(gen)));
    learnRadiusScale<double>(cal, r, p, 0.0, 50);
    if (i >= 1000) mean += std::log(radiusScale(cal)) / 3000.0;
  }
  DOUBLES_EQUAL(2.0, std::exp(mean), 0.1);
  LONGS_EQUAL(4000, cal.fixes);
}

TEST(HorizontalRadius, OneFixFromAWrongSceneMovesTheScaleABoundedStep) {
  RadiusCalibration<double> cal;
  const Eigen::Matrix2d p = Eigen::Matrix2d::Identity() * 0.01;
  for (int i = 0; i < 20; ++i) learnRadiusScale<double>(cal, Eigen::Vector2d(0.1, 0.1), p, 0.0, 5);
  const double before = cal.log_scale2;
  learnRadiusScale<double>(cal, Eigen::Vector2d(500.0, 0.0), p, 0.0, 5);  // q = 2.5e7
  // At most (ln 13.8 − (ln 2 − γ) − m) / 5.
  DOUBLES_EQUAL(before + (std::log(13.8) - 0.1159315 - before) / 5.0, cal.log_scale2, 1e-4);
  // Nothing learnt from what is not a measurement, or with learning off.
  const RadiusCalibration<double> kept = cal;
  learnRadiusScale<double>(cal, Eigen::Vector2d(std::nan(""), 0.0), p, 0.0, 5);
  learnRadiusScale<double>(cal, Eigen::Vector2d(1.0, 0.0), Eigen::Matrix2d::Zero(), 0.0, 5);
  learnRadiusScale<double>(cal, Eigen::Vector2d(1.0, 0.0), p, 0.0, 0);
  CHECK_EQUAL(kept.log_scale2, cal.log_scale2);
  CHECK_EQUAL(kept.fixes, cal.fixes);
}
