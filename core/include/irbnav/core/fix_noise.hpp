#pragma once
/// @file
/// The fixes' noise learnt online (docs/eskf.md, "Fix noise"): an IRB service's stated σ is not always its
/// noise, so the filter keeps ŝ, its estimate of the true variance over the stated one, and fuses each
/// position fix with σ = max(σ_b √ŝ, floor), σ_b = max(σ_stated, floor). After each fused fix the post-fit
/// residual e = p_fix − p̂⁺ (horizontal) and the updated covariance give one estimate of the variance,
/// e eᵀ + P⁺_hh (for an optimal filter E[e eᵀ] = R − P⁺: Mehra's covariance matching, the filtered form of
/// EM's R step), so ρ = (|e|² + tr P⁺_hh) / (2 σ_b²), clamped to [0.05, 5] (a wrong scene match must not
/// move it far), and ŝ is their running mean, settling over n fixes (the i-th fix, i = 1, 2, ..., weighs
/// 1 / min(i + 1, n), from ŝ = 1). Only a fix whose horizontal distance before the update
/// (horizontalDistance2, horizontal_radius.hpp) is within the Huber weight's reach teaches ŝ: a wrong scene
/// match would teach it that every fix is noisy.
/// Plain values, part of the filter's state and checkpoints; never allocates.

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace irbnav::core {

template <typename S>
struct FixNoiseCalibration {
  S scale2 = S(1);           ///< ŝ, the learnt variance over the stated one.
  std::uint32_t fixes = 0;   ///< Fixes that taught it.
};

/// The σ a position fix is fused with: max(σ_b √ŝ, floor), σ_b = max(σ_stated, floor), m.
template <typename S>
S fixSigmaUsed(const FixNoiseCalibration<S>& cal, double sigma_stated_m, double floor_m) {
  const S base = static_cast<S>(std::fmax(sigma_stated_m, floor_m));
  return std::fmax(base * std::sqrt(cal.scale2), static_cast<S>(floor_m));
}

/// Learns from one fused position fix: e the horizontal post-fit residual, m; p_h the updated horizontal
/// position covariance, m²; sigma_b_m the stated σ, floored; n_max ≥ 1 (< 1: nothing is learnt).
/// Non-finite inputs are ignored, before any arithmetic on them.
template <typename S>
void learnFixNoise(FixNoiseCalibration<S>& cal, const Eigen::Matrix<S, 2, 1>& e, const Eigen::Matrix<S, 2, 2>& p_h,
                   S sigma_b_m, int n_max) {
  if (n_max < 1 || !std::isfinite(e(0)) || !std::isfinite(e(1)) || !std::isfinite(p_h(0, 0)) ||
      !std::isfinite(p_h(1, 1)) || !std::isfinite(sigma_b_m) || !(sigma_b_m > S(0))) {
    return;
  }
  const S rho = (e.squaredNorm() + p_h(0, 0) + p_h(1, 1)) / (S(2) * sigma_b_m * sigma_b_m);
  const S clamped = std::fmin(std::fmax(rho, S(0.05)), S(5));
  const std::uint32_t k = cal.fixes < 0xFFFFFFFEu ? cal.fixes + 1 : cal.fixes;
  const auto settled = static_cast<std::uint32_t>(n_max);
  const S weight = S(1) / static_cast<S>(k + 1 < settled ? k + 1 : settled);
  cal.scale2 += (clamped - cal.scale2) * weight;
  cal.fixes = k;
}

}  // namespace irbnav::core
