#include "irbnav/core/drift_estimator.hpp"

#include <Eigen/LU>  // Matrix::computeInverseWithCheck (closed form for 3×3: no LU, no heap path)
#include <limits>

#include "irbnav/core/segment_runner.hpp"
#include "irbnav/core/so3.hpp"

namespace irbnav::core {

namespace {
template <typename S>
S driftTolerance() {
  return std::numeric_limits<S>::epsilon() < S(1e-10) ? S(1e-12) : S(2e-6);
}
}  // namespace

template <typename S>
void DriftSolver<S>::begin(hal::TimeUs t0_us, const Quat<S>& q0_nb, hal::TimeUs t1_us, const Quat<S>& q1_nb,
                           const Vec3<S>& initial, const DriftSolverConfig& config) {
  t0_us_ = t0_us;
  t1_us_ = t1_us;
  q0_nb_ = q0_nb;
  q1_nb_ = q1_nb;
  max_iterations_ = config.max_iterations;
  in_pass_ = false;
  done_ = max_iterations_ <= 0;
  out_ = DriftSolution<S>{};
  out_.drift_b_radps = initial;
}

template <typename S>
void DriftSolver<S>::startPass(SegmentRunner<S>& run) {
  NavState<S> s0;
  s0.t_us = t0_us_;
  s0.q_nb = q0_nb_;
  ImuCorrections<S> c;
  c.gyro_drift_b_radps = out_.drift_b_radps;
  run.setOutputs(StrapdownOutputs::kAttitudeOnly);  // the iterations need the attitude alone
  run.start(s0, c);
  sum_c_dt_ = Mat3<S>::Zero();
  t_prev_us_ = t0_us_;
  in_pass_ = true;
}

template <typename S>
bool DriftSolver<S>::endPass(SegmentRunner<S>& run) {
  in_pass_ = false;
  const NavState<S>& end = run.state();
  sum_c_dt_ += end.q_nb.toRotationMatrix() * static_cast<S>(hal::durationToSeconds(end.t_us - t_prev_us_));
  const Vec3<S> e = logQuat<S>(end.q_nb.conjugate() * q1_nb_);
  out_.residual_rad = e.norm();
  ++out_.iterations;
  if (out_.residual_rad < driftTolerance<S>()) {
    out_.converged = true;
    return true;
  }
  const Mat3<S> a = -(end.q_nb.toRotationMatrix().transpose() * sum_c_dt_);
  // Closed-form 3×3 inverse: FullPivLU would instantiate Eigen's generic heap fallback, which the
  // firmware image check (no malloc linked) rejects. A ≈ -T·I is far from singular for T > 0.
  Mat3<S> a_inv;
  bool invertible = false;
  a.computeInverseWithCheck(a_inv, invertible);
  if (!invertible) return true;
  out_.drift_b_radps += a_inv * e;
  return out_.iterations >= max_iterations_;
}

template <typename S>
bool DriftSolver<S>::work(SegmentRunner<S>& run, std::uint64_t max_steps, std::uint64_t* spent) {
  std::uint64_t left = max_steps;
  while (!done_) {
    if (!in_pass_) startPass(run);
    const std::uint64_t before = run.steps();
    const auto progress = run.advanceBy(t1_us_, left, [&](const NavState<S>& s, std::size_t) {
      sum_c_dt_ += s.q_nb.toRotationMatrix() * static_cast<S>(hal::durationToSeconds(s.t_us - t_prev_us_));
      t_prev_us_ = s.t_us;
    });
    const std::uint64_t used = run.steps() - before;
    *spent += used;
    out_.steps += used;
    left = used < left ? left - used : 0;
    if (progress == SegmentRunner<S>::Progress::kMore) return false;
    if (progress == SegmentRunner<S>::Progress::kShort) {  // the history does not reach t1: not converged
      in_pass_ = false;
      done_ = true;
    } else {
      done_ = endPass(run);
    }
    if (!done_ && left == 0) return false;
  }
  return true;
}

template <typename S>
DriftSolution<S> solveDrift(const SampleHistoryBase<S>& history, const StrapdownConfig& strapdown,
                            hal::TimeUs t0_us, const Quat<S>& q0_nb, hal::TimeUs t1_us, const Quat<S>& q1_nb,
                            const Vec3<S>& initial, const DriftSolverConfig& config) {
  SegmentRunner<S> run(history, strapdown);
  DriftSolver<S> solver;
  solver.begin(t0_us, q0_nb, t1_us, q1_nb, initial, config);
  std::uint64_t spent = 0;
  solver.work(run, UINT64_MAX, &spent);
  return solver.solution();
}

template <typename S>
Vec3<S> commutingDriftApproximation(const SampleHistoryBase<S>& history, hal::TimeUs t0_us, const Quat<S>& q0_nb,
                                    hal::TimeUs t1_us, const Quat<S>& q1_nb) {
  // Σ ω Δt by the trapezoid over the records in [t0, t1] (rate samples), as the closed form would.
  Vec3<S> sum = Vec3<S>::Zero();
  for (std::size_t i = history.upperBound(t0_us); i < history.size() && history.at(i).t_meas_us <= t1_us; ++i) {
    if (i == 0) continue;
    const ImuRecord<S>& a = history.at(i - 1);
    const ImuRecord<S>& b = history.at(i);
    const S dt = static_cast<S>(hal::durationToSeconds(b.t_meas_us - a.t_meas_us));
    sum += (Vec3<S>(a.gyro[0], a.gyro[1], a.gyro[2]) + Vec3<S>(b.gyro[0], b.gyro[1], b.gyro[2])) * (dt / S(2));
  }
  const S t = static_cast<S>(hal::durationToSeconds(t1_us - t0_us));
  return (sum - logQuat<S>(q0_nb.conjugate() * q1_nb)) / t;
}

template class DriftSolver<float>;
template class DriftSolver<double>;
template DriftSolution<float> solveDrift<float>(const SampleHistoryBase<float>&, const StrapdownConfig&, hal::TimeUs,
                                                const Quat<float>&, hal::TimeUs, const Quat<float>&,
                                                const Vec3<float>&, const DriftSolverConfig&);
template DriftSolution<double> solveDrift<double>(const SampleHistoryBase<double>&, const StrapdownConfig&,
                                                  hal::TimeUs, const Quat<double>&, hal::TimeUs,
                                                  const Quat<double>&, const Vec3<double>&,
                                                  const DriftSolverConfig&);
template Vec3<float> commutingDriftApproximation<float>(const SampleHistoryBase<float>&, hal::TimeUs,
                                                        const Quat<float>&, hal::TimeUs, const Quat<float>&);
template Vec3<double> commutingDriftApproximation<double>(const SampleHistoryBase<double>&, hal::TimeUs,
                                                          const Quat<double>&, hal::TimeUs, const Quat<double>&);

}  // namespace irbnav::core
