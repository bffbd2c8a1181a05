#pragma once
/// @file
/// Integrity monitoring: what no estimate of a hand-held (or vehicle-borne) rig can be. Both estimators check
/// their real-time state after every step and every completed rewind and replay, and the filter its
/// covariance and each position fix's innovation too. A fault makes the estimator `lost` (NavStatus::kLost:
/// no position is published), counted by reason; it forgets its fixes and estimates and starts again from the
/// next fix captured after the fault, so a late fix from before it cannot lead it back into what diverged
/// (docs/navigator.md, "Integrity"). The limits are far beyond any real walk or drive, so a healthy run never
/// trips them (the accuracy suite's walks are the check), yet well inside what a double or a float can hold,
/// so nothing non-finite or overflowing is ever written out.
/// Pure functions of plain values: never allocate, never throw.

#include <array>
#include <cmath>
#include <cstdint>

#include "irbnav/core/nav_state.hpp"
#include "irbnav/core/types.hpp"

namespace irbnav::core {

struct IntegrityLimits {
  /// Each ENU axis: twice the default working area of the fixes (hal::FixLimits).
  double max_position_m = 200'000.0;
  /// A car on a motorway; a walker does 2 m/s.
  double max_speed_mps = 100.0;
  /// The filter's 1σ position uncertainty (√ of a covariance diagonal entry of the position block).
  double max_sigma_pos_m = 10'000.0;
  /// A position fix this far from the estimate: one of the two is lost (the gate rejects at metres).
  double max_innovation_m = 10'000.0;
};

enum class IntegrityFault : std::uint8_t {
  kNone = 0,
  kNonFinite,            ///< A NaN or infinite state or covariance entry.
  kPositionOutOfBounds,  ///< A position axis beyond max_position_m.
  kSpeedBeyondLimit,     ///< |v| beyond max_speed_mps.
  kBadAttitude,          ///< |q| off 1 by more than 1e-3 (the strapdown renormalises every step).
  kCovarianceNotPositive,  ///< A diagonal entry ≤ 0.
  kCovarianceExploded,   ///< A position σ beyond max_sigma_pos_m.
  kInnovationBeyondLimit,  ///< A position fix beyond max_innovation_m of the estimate.
  kCount,
};

constexpr const char* integrityFaultName(IntegrityFault f) {
  switch (f) {
    case IntegrityFault::kNone: return "none";
    case IntegrityFault::kNonFinite: return "non-finite";
    case IntegrityFault::kPositionOutOfBounds: return "position-out-of-bounds";
    case IntegrityFault::kSpeedBeyondLimit: return "speed-beyond-limit";
    case IntegrityFault::kBadAttitude: return "bad-attitude";
    case IntegrityFault::kCovarianceNotPositive: return "covariance-not-positive";
    case IntegrityFault::kCovarianceExploded: return "covariance-exploded";
    case IntegrityFault::kInnovationBeyondLimit: return "innovation-beyond-limit";
    case IntegrityFault::kCount: break;
  }
  return "unknown";
}

/// Counts by fault, for the diagnostics of both estimators.
struct IntegrityCounters {
  std::array<std::uint32_t, static_cast<std::size_t>(IntegrityFault::kCount)> faults{};
  std::uint32_t losses = 0;               ///< Times the estimator became lost (one fault each).
  std::uint32_t fixes_before_reset = 0;   ///< Fixes refused: captured before the last loss.
  void count(IntegrityFault f) {
    ++faults[static_cast<std::size_t>(f)];
    ++losses;
  }
  std::uint32_t of(IntegrityFault f) const { return faults[static_cast<std::size_t>(f)]; }
};

/// Every coefficient finite, by std::isfinite (Eigen's allFinite subtracts, and ∞ - ∞ raises FE_INVALID).
template <typename Derived>
bool allFiniteQuietly(const Eigen::DenseBase<Derived>& m) {
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    if (!std::isfinite(m.derived().coeff(i))) return false;
  }
  return true;
}

/// The navigation state's own checks (both estimators).
template <typename S>
IntegrityFault checkNavState(const NavState<S>& s, const IntegrityLimits& limits) {
  // Finite first: an ordered comparison with a NaN raises FE_INVALID.
  if (!allFiniteQuietly(s.p_n_m) || !allFiniteQuietly(s.v_n_mps) || !allFiniteQuietly(s.q_nb.coeffs())) {
    return IntegrityFault::kNonFinite;
  }
  if (s.p_n_m.cwiseAbs().maxCoeff() > static_cast<S>(limits.max_position_m)) {
    return IntegrityFault::kPositionOutOfBounds;
  }
  if (s.v_n_mps.norm() > static_cast<S>(limits.max_speed_mps)) return IntegrityFault::kSpeedBeyondLimit;
  if (std::fabs(static_cast<double>(s.q_nb.norm()) - 1.0) > 1e-3) return IntegrityFault::kBadAttitude;
  return IntegrityFault::kNone;
}

/// A covariance's diagonal (the filter's): finite, positive, and its position block's σ within the limit.
template <typename S, int N>
IntegrityFault checkCovarianceDiagonal(const Eigen::Matrix<S, N, N>& p, const IntegrityLimits& limits) {
  const Eigen::Matrix<S, N, 1> d = p.diagonal();
  if (!allFiniteQuietly(d)) return IntegrityFault::kNonFinite;
  if (d.minCoeff() <= S(0)) return IntegrityFault::kCovarianceNotPositive;
  const double max_var = static_cast<double>(d.template head<3>().maxCoeff());
  if (max_var > limits.max_sigma_pos_m * limits.max_sigma_pos_m) return IntegrityFault::kCovarianceExploded;
  return IntegrityFault::kNone;
}

}  // namespace irbnav::core
