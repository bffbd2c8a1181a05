#include "irbnav/core/gravity.hpp"

#include <cmath>

#include "CppUTest/TestHarness.h"

using irbnav::core::GravityConfig;
using irbnav::core::GravityModel;
using irbnav::core::normalGravityMps2;

TEST_GROUP(Gravity){};

TEST(Gravity, EquatorAndPoleMatchWgs84) {
  // NIMA TR8350.2 table 3.4: γ_e = 9.7803253359, γ_p = 9.8321849378 m/s².
  DOUBLES_EQUAL(9.7803253359, normalGravityMps2(0.0, 0.0), 1e-9);
  DOUBLES_EQUAL(9.8321849378, normalGravityMps2(M_PI / 2, 0.0), 1e-9);
}

TEST(Gravity, TurinIsNearStandardGravity) {
  // Torino (the paper's site), 45.06° N: normal gravity ≈ 9.8064 m/s² at the ellipsoid.
  const double g = normalGravityMps2(45.06 * M_PI / 180.0, 0.0);
  DOUBLES_EQUAL(9.80625, g, 3e-4);
}

TEST(Gravity, FreeAirGradientIsAbout3086MicroGalPerMetre) {
  const double lat = 45.0 * M_PI / 180.0;
  const double dg = normalGravityMps2(lat, 0.0) - normalGravityMps2(lat, 1000.0);
  DOUBLES_EQUAL(3.086e-3, dg, 5e-6);
}

TEST(Gravity, ConfigSelectsTheModel) {
  GravityConfig c;
  DOUBLES_EQUAL(irbnav::core::kStandardGravityMps2, irbnav::core::gravityMagnitudeMps2(c), 0.0);
  c.model = GravityModel::kNormal;
  c.latitude_rad = 0.0;
  DOUBLES_EQUAL(9.7803253359, irbnav::core::gravityMagnitudeMps2(c), 1e-9);
}
