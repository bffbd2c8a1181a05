#include "irbnav/core/gravity.hpp"

#include <cmath>

namespace irbnav::core {

namespace {
// WGS-84 defining and derived constants, NIMA TR8350.2 (3rd ed., 2000), tables 3.1 and 3.3.
constexpr double kSemiMajorAxisM = 6378137.0;               // a
constexpr double kFlattening = 1.0 / 298.257223563;          // f
constexpr double kFirstEccentricitySq = 6.69437999014e-3;    // e²
constexpr double kEquatorialGravityMps2 = 9.7803253359;      // γ_e
constexpr double kSomiglianaK = 1.931852652458e-3;           // k = (b γ_p)/(a γ_e) - 1
constexpr double kGravityRatioM = 3.44978650684e-3;          // m = ω² a² b / GM
}  // namespace

double normalGravityMps2(double latitude_rad, double height_m) {
  const double s2 = std::sin(latitude_rad) * std::sin(latitude_rad);
  // Somigliana, eq. 4-1.
  const double gamma = kEquatorialGravityMps2 * (1.0 + kSomiglianaK * s2) / std::sqrt(1.0 - kFirstEccentricitySq * s2);
  // Height above the ellipsoid, eq. 4-3 (Taylor series to second order in h).
  const double a = kSemiMajorAxisM;
  const double h = height_m;
  return gamma * (1.0 - (2.0 / a) * (1.0 + kFlattening + kGravityRatioM - 2.0 * kFlattening * s2) * h +
                  (3.0 / (a * a)) * h * h);
}

double gravityMagnitudeMps2(const GravityConfig& config) {
  switch (config.model) {
    case GravityModel::kConstant: return kStandardGravityMps2;
    case GravityModel::kNormal: return normalGravityMps2(config.latitude_rad, config.height_m);
  }
  return kStandardGravityMps2;
}

}  // namespace irbnav::core
