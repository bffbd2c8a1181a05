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
DriftSolution<S> solveDrift(const SampleHistoryBase<S>& history, const StrapdownConfig& strapdown,
                            hal::TimeUs t0_us, const Quat<S>& q0_nb, hal::TimeUs t1_us, const Quat<S>& q1_nb,
                            const Vec3<S>& initial, const DriftSolverConfig& config) {
  DriftSolution<S> out;
  out.drift_b_radps = initial;
  NavState<S> s0;
  s0.t_us = t0_us;
  s0.q_nb = q0_nb;
  SegmentRunner<S> run(history, strapdown);
  run.setOutputs(StrapdownOutputs::kAttitudeOnly);  // the iterations need the attitude alone
  for (int it = 0; it < config.max_iterations; ++it) {
    ImuCorrections<S> c;
    c.gyro_drift_b_radps = out.drift_b_radps;
    run.start(s0, c);
    Mat3<S> sum_c_dt = Mat3<S>::Zero();
    hal::TimeUs t_prev = t0_us;
    const bool covered = run.advanceTo(t1_us, [&](const NavState<S>& s, std::size_t) {
      sum_c_dt += s.q_nb.toRotationMatrix() * static_cast<S>(hal::durationToSeconds(s.t_us - t_prev));
      t_prev = s.t_us;
    });
    if (!covered) break;
    const NavState<S>& end = run.state();
    sum_c_dt += end.q_nb.toRotationMatrix() * static_cast<S>(hal::durationToSeconds(end.t_us - t_prev));
    const Vec3<S> e = logQuat<S>(end.q_nb.conjugate() * q1_nb);
    out.residual_rad = e.norm();
    out.iterations = it + 1;
    if (out.residual_rad < driftTolerance<S>()) {
      out.converged = true;
      break;
    }
    const Mat3<S> a = -(end.q_nb.toRotationMatrix().transpose() * sum_c_dt);
    // Closed-form 3×3 inverse: FullPivLU would instantiate Eigen's generic heap fallback, which the
    // firmware image check (no malloc linked) rejects. A ≈ -T·I is far from singular for T > 0.
    Mat3<S> a_inv;
    bool invertible = false;
    a.computeInverseWithCheck(a_inv, invertible);
    if (!invertible) break;
    out.drift_b_radps += a_inv * e;
  }
  out.steps = run.steps();
  return out;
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
