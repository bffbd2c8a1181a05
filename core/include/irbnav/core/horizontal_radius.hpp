#pragma once
/// @file
/// The horizontal 95 % radius of a 2-D Gaussian position error: the r with P(|e| ≤ r) = 0.95 for
/// e ~ N(0, C), C the East/North covariance (m²). Exact, not the circular approximation (docs/eskf.md,
/// "Uncertainty"):
/// with σ₁ ≥ σ₂ the standard deviations along C's principal axes and k = σ₂ / σ₁,
///   P(|e| ≤ r) = 1 − (1/2π) ∫₀^{2π} exp(−r² / (2 σ₁² (cos²θ + k² sin²θ))) dθ,
/// so r = σ₁ g(k), g from 1.959964 (k = 0: a line, the 1-D 95 % quantile) to 2.447747 (k = 1: a circle,
/// √(−2 ln 0.05)). g is tabulated at k = i/16 and interpolated linearly: the probability inside the radius
/// is 0.95 within 2e-4 (tested against the integral).
/// RadiusCalibration learns, from the position fixes, how much the covariance understates the error: the
/// scale λ² of the covariance that makes the fixes' horizontal innovations consistent with it (below).
/// Pure arithmetic: never allocates, never throws. Float and double.

#include <array>
#include <cmath>
#include <cstdint>

#include "irbnav/core/types.hpp"

namespace irbnav::core {

/// g(i/16), i = 0..16, from the integral above (bisection to 1e-9 on a 4,000-point rule).
inline constexpr std::array<double, 17> kRadius95Table = {
    1.959964, 1.960963, 1.963986, 1.969117, 1.976505, 1.986387, 1.999124, 2.015295, 2.035859,
    2.062178, 2.095579, 2.136791, 2.185802, 2.242096, 2.304967, 2.373719, 2.447747};

/// The 95 % radius of the covariance [[c_ee, c_en], [c_en, c_nn]], m; negative when the covariance is
/// not finite or not positive semi-definite (within rounding).
template <typename S>
S horizontalRadius95(S c_ee, S c_en, S c_nn) {
  // Tested before any arithmetic: no floating-point exception for an input that is not finite.
  if (!std::isfinite(c_ee) || !std::isfinite(c_en) || !std::isfinite(c_nn)) return S(-1);
  const S half_trace = (c_ee + c_nn) / S(2);
  const S half_diff = (c_ee - c_nn) / S(2);
  const S root = std::sqrt(half_diff * half_diff + c_en * c_en);
  const S l1 = half_trace + root;
  S l2 = half_trace - root;
  if (!std::isfinite(l1) || !(l1 > S(0))) return S(-1);
  if (l2 < S(0)) {
    if (l2 < -S(1e-6) * l1) return S(-1);
    l2 = S(0);  // rounding of a singular covariance
  }
  const S k = std::sqrt(l2 / l1);
  const S x = k * S(16);
  const int i = x >= S(16) ? 15 : static_cast<int>(x);
  const S f = x - static_cast<S>(i);
  const S g0 = static_cast<S>(kRadius95Table[static_cast<std::size_t>(i)]);
  const S g1 = static_cast<S>(kRadius95Table[static_cast<std::size_t>(i) + 1]);
  return std::sqrt(l1) * (g0 + f * (g1 - g0));
}

/// The covariance's scale, learnt online. At each position fix, the horizontal innovation r (fix − estimate,
/// East/North, m) against its covariance S = P_h + σ² I gives q = rᵀ S⁻¹ r, which is χ²(2) when the filter is
/// consistent: E[ln q] = ln 2 − γ (q/2 is then Exp(1); γ Euler's constant). A filter whose covariance
/// understates the error by λ² has ln q larger by about ln λ², so
///   m ← m + (clamp(ln q, ln 0.002, ln 13.8) − (ln 2 − γ) − m) / min(k + 2, n_max),   λ = √e^m,
/// starting from m = 0 (λ = 1, weighed as two fixes); the clamp (χ²(2)'s 0.1 % and
/// 99.9 % points) keeps one fix from a wrong scene from moving λ far. It is an approximation (S's fix part
/// is not scaled); docs/accuracy.md, "Uncertainty", measures what it covers.
template <typename S>
struct RadiusCalibration {
  S log_scale2 = S(0);      ///< m = ln λ²
  std::uint32_t fixes = 0;  ///< k, the fixes learnt from
};

/// q = rᵀ (P_h + σ² I)⁻¹ r: a position fix's horizontal innovation r (m) against the covariance block P_h (m²)
/// and the fix's σ (m), χ²(2) for a consistent filter; +∞ when it cannot be formed (a non-finite input,
/// S not positive). Inputs are checked before any arithmetic on them.
template <typename S>
S horizontalDistance2(const Eigen::Matrix<S, 2, 1>& r, const Eigen::Matrix<S, 2, 2>& p_h, S sigma_m) {
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(p_h(i))) return S(INFINITY);
  }
  if (!std::isfinite(r(0)) || !std::isfinite(r(1)) || !std::isfinite(sigma_m)) return S(INFINITY);
  const S a = p_h(0, 0) + sigma_m * sigma_m, b = p_h(0, 1), c = p_h(1, 0), d = p_h(1, 1) + sigma_m * sigma_m;
  const S det = a * d - b * c;
  if (!std::isfinite(det) || !(det > S(0))) return S(INFINITY);
  return (d * r(0) * r(0) - (b + c) * r(0) * r(1) + a * r(1) * r(1)) / det;
}

/// One position fix's distance q (horizontalDistance2; not finite: nothing is learnt), with n_max ≥ 1 the
/// number of fixes the mean settles to (an exponential mean after them).
template <typename S>
void learnRadiusScale(RadiusCalibration<S>& cal, S q, int n_max) {
  if (n_max < 1 || !std::isfinite(q)) return;
  const S ln_q = std::fmin(std::fmax(std::log(std::fmax(q, S(1e-30))), S(-6.2146)), S(2.6247));  // ln 0.002, ln 13.8
  const S mean_ln_chi2_of_2 = S(0.1159315);                                                         // ln 2 − γ
  const std::uint32_t k = cal.fixes < 0xFFFFFFFEu ? cal.fixes + 1 : cal.fixes;
  const auto settled = static_cast<std::uint32_t>(n_max);
  const S weight = S(1) / static_cast<S>(k + 2 < settled ? k + 2 : settled);
  cal.log_scale2 += (ln_q - mean_ln_chi2_of_2 - cal.log_scale2) * weight;
  cal.fixes = k;
}

/// The same from the innovation r, the covariance block p_h (m²) and the fix's σ (m).
template <typename S>
void learnRadiusScale(RadiusCalibration<S>& cal, const Eigen::Matrix<S, 2, 1>& r, const Eigen::Matrix<S, 2, 2>& p_h,
                      S sigma_m, int n_max) {
  learnRadiusScale<S>(cal, horizontalDistance2<S>(r, p_h, sigma_m), n_max);
}

/// λ = √e^m, the radius's factor.
template <typename S>
S radiusScale(const RadiusCalibration<S>& cal) {
  return std::exp(cal.log_scale2 / S(2));
}

}  // namespace irbnav::core
