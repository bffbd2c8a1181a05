#pragma once
/// @file
/// Gravity in the local ENU navigation frame: g_n = (0, 0, -g).
///
/// Two models, chosen in the strapdown's configuration:
/// - kConstant: standard gravity g = 9.80665 m/s² (the paper's setting; BIPM definition).
/// - kNormal: WGS-84 normal gravity at the reference latitude and ellipsoidal height, Somigliana's closed
///   formula (NIMA TR8350.2, 3rd ed., eq. 4-1) with the second-order height correction (eq. 4-3).
/// g is evaluated once, at the configured reference point: indoors the navigated height moves by metres,
/// which changes g by ~3e-6 m/s² per metre (below any phone or GX3-35 accelerometer's resolution).
/// The navigation frame is a local, non-rotating level frame: Earth rate (7.3e-5 rad/s) and transport rate
/// are neglected, as in the paper (docs/conventions.md).

#include <cstdint>

namespace irbnav::core {

inline constexpr double kStandardGravityMps2 = 9.80665;

enum class GravityModel : std::uint8_t { kConstant, kNormal };

struct GravityConfig {
  GravityModel model = GravityModel::kConstant;
  double latitude_rad = 0.0;  ///< Geodetic latitude of the site (kNormal only).
  double height_m = 0.0;      ///< Ellipsoidal height of the site (kNormal only).
};

/// WGS-84 normal gravity magnitude, m/s², at geodetic latitude and ellipsoidal height.
double normalGravityMps2(double latitude_rad, double height_m);

/// Magnitude of gravity under the configured model, m/s².
double gravityMagnitudeMps2(const GravityConfig& config);

}  // namespace irbnav::core
