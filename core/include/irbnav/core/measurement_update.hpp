#pragma once
/// @file
/// The error-state filter's one measurement update: every aiding source (aid_sources.hpp) describes what it
/// measures of the 15-dimensional error state δx = [δp_n, δv_n, δθ_n, δb_a, δb_g] (error_state_filter.hpp)
/// as a Measurement, and fuseMeasurement gates it and fuses it in Joseph form (Solà 2017, §6.2):
///   S = H P Hᵀ + R,  K = P Hᵀ S⁻¹,  δx = K r,  P ← (I - K H) P (I - K H)ᵀ + K R Kᵀ,
/// with R = σ² I. The gate takes the Mahalanobis distance d² = rᵀ (S + floor² I)⁻¹ r against χ² (a floor
/// keeps a filter optimistic about its own error from refusing a good measurement); a gated measurement
/// changes nothing, unless it is the (lockout + 1)-th of its source in a row, which is fused (kForced), or
/// with reset_on_lockout handed back to the source for a reset of the states it measures.
/// Two forms of H, each with its own arithmetic (both exact in what they leave out):
///   - a block: H selects three consecutive states (a position or an attitude fix), S⁻¹ by Cholesky;
///   - a row: a scalar measurement h δx (a pedestrian constraint), S a number.
/// Each source keeps an AidStatus: its counters and its last innovation's test ratio, part of the filter's
/// state and of its checkpoints, so after a rewind they count what the final timeline fused.
/// The kernel does not touch the nominal state: it returns δx, which the filter injects. Fixed-size,
/// coefficient-based products only (no heap, no large stack buffers: the Cortex-M4F image); never throws.

#include <cstdint>

#include "irbnav/core/types.hpp"

namespace irbnav::core {

/// kForced: beyond the gate, fused anyway after the gate's lockout rejections in a row.
enum class UpdateOutcome : std::uint8_t { kApplied, kGated, kForced, kInvalid };

struct UpdateResult {
  UpdateOutcome outcome = UpdateOutcome::kInvalid;
  double mahalanobis2 = 0.0;  ///< rᵀ (S + floor² I)⁻¹ r, the gate's distance
  /// kForced by a gate with reset_on_lockout: nothing fused, the caller resets the measured states.
  bool reset = false;
};

/// A source's gate. chi2 ≤ 0: no gate (every valid measurement is fused).
struct AidGate {
  double chi2 = 0.0;
  double floor = 0.0;  ///< In the measurement's unit (m, rad, m/s).
  int lockout = 0;
  /// After the lockout, the measurement is not fused but reported for a reset (UpdateResult::reset): a
  /// linearised update of an innovation that large (an attitude tens of degrees off) is not to be trusted.
  bool reset_on_lockout = false;
  /// Huber weighting (block measurements): a fused measurement whose distance against S alone,
  /// d_S² = rᵀ S⁻¹ r, exceeds k² m (m = 3) is fused with R / w, w = k √m / d_S, so its weight falls as its
  /// distance grows instead of dropping to zero at the gate (0: off).
  double huber_k = 0.0;
};

/// One aiding source's statistics (PX4 EKF2's estimator_aid_source). 16 bytes: it is in every checkpoint
/// (the firmware keeps ten).
struct AidStatus {
  std::uint32_t fused = 0;   ///< Applied or forced.
  std::uint32_t gated = 0;   ///< Refused by the gate.
  float test_ratio = 0.0f;   ///< The last measurement's d² / χ² (d² without a gate).
  std::uint16_t forced = 0;  ///< Beyond the gate, fused after the lockout (stops at 65,535).
  std::int16_t gated_in_a_row = 0;
};

/// H = [0 … I₃ … 0] with the identity at column `first`; the innovation r and σ per axis.
template <typename S>
struct BlockMeasurement {
  int first = 0;
  Vec3<S> r = Vec3<S>::Zero();
  S sigma = S(0);
};

/// A scalar measurement: H = h (a row), the innovation r and σ.
template <typename S>
struct RowMeasurement {
  Row15<S> h = Row15<S>::Zero();
  S r = S(0);
  S sigma = S(0);
};

/// Gates and fuses a block measurement into p (symmetric on entry); on a fusion writes the error to inject
/// into dx and leaves p to be symmetrised by the caller's reset. kInvalid (nothing changed) when S is not
/// positive definite.
template <typename S>
UpdateResult fuseMeasurement(Mat15<S>& p, const BlockMeasurement<S>& m, const AidGate& gate, AidStatus& status,
                             Vec15<S>& dx);
/// The same for a scalar measurement.
template <typename S>
UpdateResult fuseMeasurement(Mat15<S>& p, const RowMeasurement<S>& m, const AidGate& gate, AidStatus& status,
                             Vec15<S>& dx);

}  // namespace irbnav::core
