#pragma once
/// @file
/// Gyro drift from two consecutive attitude fixes (the paper's 3-equation system), solved *exactly* on
/// SO(3): the drift d (body, rad/s) for which the strapdown, started at q0 at t0 with the recorded gyro
/// samples minus d, ends at q1 at t1. The closed form d = (Σ ω Δt - Log(q0ᵀ q1)) / T treats the rotation
/// increments as commuting, and on handheld motion it is off by > 0.2 rad/s in 12-23 % of fix pairs
/// (docs/navigator.md, "The estimators"); here Gauss-Newton iterates on the end-attitude residual
///   e(d) = Log(q_end(d)⁻¹ q1),  q_end(d + δ) ≈ q_end(d) Exp(A δ),  A = -C(q_end)ᵀ Σ_k C(q_k) Δt_k,
/// δ = A⁻¹ e, each iteration re-integrating the segment through SegmentRunner (so the solution is exact
/// for the integrator the navigator actually runs). Never allocates.

#include <cstdint>

#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/strapdown.hpp"
#include "irbnav/core/types.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::core {

template <typename S>
struct DriftSolution {
  Vec3<S> drift_b_radps = Vec3<S>::Zero();
  S residual_rad = S(0);   ///< |e| after the last iteration.
  int iterations = 0;
  bool converged = false;  ///< |e| below tolerance (1e-12 rad double, 2e-6 rad float).
  std::uint64_t steps = 0; ///< Strapdown steps spent (for the replay budget).
};

struct DriftSolverConfig {
  int max_iterations = 8;
};

template <typename S>
DriftSolution<S> solveDrift(const SampleHistoryBase<S>& history, const StrapdownConfig& strapdown,
                            hal::TimeUs t0_us, const Quat<S>& q0_nb, hal::TimeUs t1_us, const Quat<S>& q1_nb,
                            const Vec3<S>& initial_drift_b_radps, const DriftSolverConfig& config = {});

/// The closed form that treats rotations as commuting (for comparison in tests and reports only).
template <typename S>
Vec3<S> commutingDriftApproximation(const SampleHistoryBase<S>& history, hal::TimeUs t0_us, const Quat<S>& q0_nb,
                                    hal::TimeUs t1_us, const Quat<S>& q1_nb);

}  // namespace irbnav::core
