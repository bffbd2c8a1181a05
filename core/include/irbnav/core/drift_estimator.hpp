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
class SegmentRunner;

/// solveDrift() in parts, for a caller that spreads the work over several calls (the navigator's budget):
/// begin() takes the problem, work() runs the iterations' passes through `run` for at most `max_steps`
/// strapdown steps a call and is true when the solution is final. The same operations as solveDrift(),
/// in the same order: the same bits however the work is split. Never allocates.
template <typename S>
class DriftSolver {
 public:
  void begin(hal::TimeUs t0_us, const Quat<S>& q0_nb, hal::TimeUs t1_us, const Quat<S>& q1_nb,
             const Vec3<S>& initial_drift_b_radps, const DriftSolverConfig& config);
  /// The strapdown steps spent are added to *spent.
  bool work(SegmentRunner<S>& run, std::uint64_t max_steps, std::uint64_t* spent);
  const DriftSolution<S>& solution() const { return out_; }
  hal::TimeUs startUs() const { return t0_us_; }  ///< Where each pass starts (the caller keeps it in history).

 private:
  void startPass(SegmentRunner<S>& run);
  bool endPass(SegmentRunner<S>& run);  // true when the iterations are over

  hal::TimeUs t0_us_ = 0;
  hal::TimeUs t1_us_ = 0;
  Quat<S> q0_nb_ = Quat<S>::Identity();
  Quat<S> q1_nb_ = Quat<S>::Identity();
  int max_iterations_ = 0;
  bool in_pass_ = false;
  bool done_ = true;
  Mat3<S> sum_c_dt_ = Mat3<S>::Zero();
  hal::TimeUs t_prev_us_ = 0;
  DriftSolution<S> out_{};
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
