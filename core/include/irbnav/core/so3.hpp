#pragma once
/// @file
/// Rotations: the exponential and logarithm maps between rotation vectors and unit quaternions, and the
/// skew-symmetric matrix. Conventions (docs/conventions.md): Hamilton quaternions, q_ab maps frame b to a,
/// composition q_ac = q_ab ⊗ q_bc, so a body-frame rotation increment is applied on the right.
/// Formulas: J. Solà, "Quaternion kinematics for the error-state Kalman filter" (2017): the exponential
/// map of a rotation vector φ = θu is q = [cos(θ/2), u sin(θ/2)] and its inverse is
/// φ = 2 atan2(|q_v|, q_w) q_v / |q_v|. Both are evaluated by Taylor series at small angles (exp below
/// kExpSeriesAngleRad, log below ε^(1/4)), where the series' truncation error is below the scalar's
/// rounding, so they are small-angle safe and exact at 0.
/// Header-only, templated on the scalar; never allocates, never throws.

#include <cmath>
#include <limits>

#include "irbnav/core/types.hpp"

namespace irbnav::core {

/// [v]×: the matrix with hat(v) * w == v.cross(w).
template <typename S>
Mat3<S> hat(const Vec3<S>& v) {
  Mat3<S> m;
  m << S(0), -v.z(), v.y(), v.z(), S(0), -v.x(), -v.y(), v.x(), S(0);
  return m;
}

/// Angle below which exp and log switch to their Taylor series: ε^(1/4).
template <typename S>
S smallAngleThreshold() {
  return std::sqrt(std::sqrt(std::numeric_limits<S>::epsilon()));
}

/// Angle below which exp uses its series to θ⁸: the first omitted terms, (θ/2)¹⁰/10! and (θ/2)¹⁰/(2·11!),
/// are below 3e-17 there, under double's rounding (1.1e-16), and the per-sample increments of a 100 Hz
/// IMU (≤ 0.1 rad) take the series path: no sqrt, no sin/cos in the strapdown's inner loop.
inline constexpr double kExpSeriesAngleRad = 0.2;

/// Exp: rotation vector (rad) → unit quaternion. Exact to rounding for every angle, including 0.
template <typename S>
Quat<S> expQuat(const Vec3<S>& phi_rad) {
  const S theta2 = phi_rad.squaredNorm();
  S w;
  S k;  // sin(θ/2)/θ
  if (theta2 < static_cast<S>(kExpSeriesAngleRad * kExpSeriesAngleRad)) {
    // cos(θ/2) = 1 - θ²/8 + θ⁴/384 - θ⁶/46080 + θ⁸/10321920, by Horner in θ²
    w = S(1) + theta2 * (S(-1.0 / 8) + theta2 * (S(1.0 / 384) + theta2 * (S(-1.0 / 46080) + theta2 * S(1.0 / 10321920))));
    // sin(θ/2)/θ = 1/2 - θ²/48 + θ⁴/3840 - θ⁶/645120 + θ⁸/185794560
    k = S(0.5) + theta2 * (S(-1.0 / 48) + theta2 * (S(1.0 / 3840) + theta2 * (S(-1.0 / 645120) + theta2 * S(1.0 / 185794560))));
  } else {
    const S theta = std::sqrt(theta2);
    w = std::cos(theta / S(2));
    k = std::sin(theta / S(2)) / theta;
  }
  return Quat<S>(w, k * phi_rad.x(), k * phi_rad.y(), k * phi_rad.z());
}

/// Log: unit quaternion → rotation vector (rad) with angle in [0, π] (the shorter of q and -q).
template <typename S>
Vec3<S> logQuat(const Quat<S>& q) {
  S w = q.w();
  Vec3<S> v = q.vec();
  if (w < S(0)) {
    w = -w;
    v = -v;
  }
  const S n2 = v.squaredNorm();
  const S n = std::sqrt(n2);
  S k;  // θ / |q_v|
  if (n < smallAngleThreshold<S>()) {
    // 2 atan2(n, w)/n = (2/w)(1 - n²/(3w²)) + O(n⁴); w ≈ 1 here.
    k = (S(2) / w) * (S(1) - n2 / (S(3) * w * w));
  } else {
    k = S(2) * std::atan2(n, w) / n;
  }
  return k * v;
}

/// Angle of the rotation between two attitudes, rad, in [0, π].
template <typename S>
S angleBetween(const Quat<S>& a, const Quat<S>& b) {
  return logQuat<S>(a.conjugate() * b).norm();
}

}  // namespace irbnav::core
