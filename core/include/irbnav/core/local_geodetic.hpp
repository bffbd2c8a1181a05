#pragma once
/// @file
/// The local ENU frame around a geodetic origin, to latitude, longitude and height, on a flat-earth
/// approximation: metres to degrees by the WGS-84 radii of curvature at the origin (meridian M, prime
/// vertical N; e.g. Groves, "Principles of GNSS, Inertial, and Multisensor Integrated Navigation Systems",
/// 2nd ed., eq. 2.105-2.106). Over an indoor walk (< 1 km) the error is below a millimetre per 100 m.
/// Used by the emulated GX3-35's GPS and the solution stream's NMEA sentences. Never allocates.

#include <cmath>

namespace irbnav::core {

struct GeodeticPoint {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  double h_m = 0.0;  ///< Height above the ellipsoid.
};

/// The geodetic point of ENU position (e, n, u) metres around `origin`.
inline GeodeticPoint enuToGeodetic(const GeodeticPoint& origin, double e_m, double n_m, double u_m) {
  constexpr double kA = 6378137.0;          // WGS-84 semi-major axis, m
  constexpr double kE2 = 6.69437999014e-3;  // WGS-84 first eccentricity squared
  const double lat0 = origin.lat_deg * M_PI / 180.0;
  const double s = std::sin(lat0);
  const double n_r = kA / std::sqrt(1.0 - kE2 * s * s);
  const double m_r = n_r * (1.0 - kE2) / (1.0 - kE2 * s * s);
  GeodeticPoint p;
  p.lat_deg = origin.lat_deg + n_m / (m_r + origin.h_m) * 180.0 / M_PI;
  p.lon_deg = origin.lon_deg + e_m / ((n_r + origin.h_m) * std::cos(lat0)) * 180.0 / M_PI;
  p.h_m = origin.h_m + u_m;
  return p;
}

}  // namespace irbnav::core
