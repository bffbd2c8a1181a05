#include "irbnav/core/velocity_bias_estimator.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "irbnav/core/segment_runner.hpp"

namespace irbnav::core {

namespace {

template <typename S>
struct WindowResult {
  Vec3<S> p1 = Vec3<S>::Zero();
  Vec3<S> p2 = Vec3<S>::Zero();
  Vec3<S> v_end = Vec3<S>::Zero();
  Mat3<S> dp1_db = Mat3<S>::Zero();  ///< ∂p(t1)/∂b (kBiasSensitivity runs only)
  Mat3<S> dp2_db = Mat3<S>::Zero();  ///< ∂p(t2)/∂b
  Mat3<S> dv_end_db = Mat3<S>::Zero();
  bool covered = true;
};

/// Integrates from a0 with v0 = 0, b = 0: drift01 to a1 (attitude reset there if it has one), drift12 to
/// a2; with a2 == nullptr the window ends at a1. The run's outputs choose whether the bias sensitivity is
/// carried. Everything else follows by affinity: v0 adds v0·(t - t0) to p and v0 to v, b adds ∂/∂b · b.
template <typename S>
WindowResult<S> runWindow(SegmentRunner<S>& run, const FixAnchor<S>& a0, const FixAnchor<S>& a1,
                          const FixAnchor<S>* a2, const Vec3<S>& bias, const Vec3<S>& drift01,
                          const Vec3<S>& drift12) {
  WindowResult<S> out;
  NavState<S> s0;
  s0.t_us = a0.t_us;
  s0.p_n_m = a0.p_n_m;
  s0.q_nb = a0.q_nb;
  run.start(s0, ImuCorrections<S>{bias, drift01});
  out.covered = run.advanceTo(a1.t_us);
  out.p1 = run.state().p_n_m;
  out.v_end = run.state().v_n_mps;
  out.dp1_db = run.strapdown().biasSensitivity().dp_db;
  out.dv_end_db = run.strapdown().biasSensitivity().dv_db;
  if (a2 == nullptr) return out;
  if (a1.has_attitude) {
    NavState<S> s = run.state();
    s.q_nb = a1.q_nb;
    run.resetState(s);
  }
  run.setCorrections(ImuCorrections<S>{bias, drift12});
  out.covered = run.advanceTo(a2->t_us) && out.covered;
  out.p2 = run.state().p_n_m;
  out.v_end = run.state().v_n_mps;
  out.dp2_db = run.strapdown().biasSensitivity().dp_db;
  out.dv_end_db = run.strapdown().biasSensitivity().dv_db;
  return out;
}

}  // namespace

template <typename S>
VelocityBiasSolution<S> solveVelocityBias(const SampleHistoryBase<S>& history, const StrapdownConfig& strapdown,
                                          const FixAnchor<S>& a0, const FixAnchor<S>& a1, const FixAnchor<S>& a2,
                                          const Vec3<S>& drift01, const Vec3<S>& drift12,
                                          const Vec3<S>& fallback_bias, double max_condition) {
  using Mat6 = Eigen::Matrix<S, 6, 6>;
  using Vec6 = Eigen::Matrix<S, 6, 1>;
  VelocityBiasSolution<S> out;
  SegmentRunner<S> run(history, strapdown);
  run.setOutputs(StrapdownOutputs::kBiasSensitivity);  // one pass gives P1, P2 and B1, B2
  const WindowResult<S> base = runWindow<S>(run, a0, a1, &a2, Vec3<S>::Zero(), drift01, drift12);
  out.covered = base.covered;
  const S t1 = static_cast<S>(hal::durationToSeconds(a1.t_us - a0.t_us));
  const S t2 = static_cast<S>(hal::durationToSeconds(a2.t_us - a0.t_us));
  Mat6 a;
  a.template block<3, 3>(0, 0) = Mat3<S>::Identity() * t1;
  a.template block<3, 3>(3, 0) = Mat3<S>::Identity() * t2;
  a.template block<3, 3>(0, 3) = base.dp1_db;  // = -B1
  a.template block<3, 3>(3, 3) = base.dp2_db;  // = -B2
  Vec6 rhs;
  rhs.template head<3>() = a1.p_n_m - base.p1;
  rhs.template tail<3>() = a2.p_n_m - base.p2;
  const Eigen::JacobiSVD<Mat6> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto sv = svd.singularValues();
  out.condition = sv(5) > S(0) ? static_cast<double>(sv(0) / sv(5)) : INFINITY;
  Vec6 x = svd.solve(rhs);
  if (!(out.condition <= max_condition) || !x.allFinite()) {
    // Keep the bias; least squares for the velocity over the same six equations.
    out.ill_conditioned = true;
    const Vec3<S> p1 = base.p1 - (a.template block<3, 3>(0, 3) * -fallback_bias);
    const Vec3<S> p2 = base.p2 - (a.template block<3, 3>(3, 3) * -fallback_bias);
    // min |T1 v - (a1 - p1)|² + |T2 v - (a2 - p2)|²  →  v = (T1 r1 + T2 r2) / (T1² + T2²)
    x.template head<3>() = (t1 * (a1.p_n_m - p1) + t2 * (a2.p_n_m - p2)) / (t1 * t1 + t2 * t2);
    x.template tail<3>() = fallback_bias;
  }
  out.v0_n_mps = x.template head<3>();
  out.accel_bias_b_mps2 = x.template tail<3>();
  out.v_last_n_mps = base.v_end + out.v0_n_mps + base.dv_end_db * out.accel_bias_b_mps2;
  out.steps = run.steps();
  return out;
}

template <typename S>
VelocityBiasSolution<S> solveVelocityTwoFixes(const SampleHistoryBase<S>& history, const StrapdownConfig& strapdown,
                                              const FixAnchor<S>& a0, const FixAnchor<S>& a1, const Vec3<S>& drift01,
                                              const Vec3<S>& bias) {
  VelocityBiasSolution<S> out;
  SegmentRunner<S> run(history, strapdown);
  const WindowResult<S> base = runWindow<S>(run, a0, a1, nullptr, bias, drift01, drift01);
  out.covered = base.covered;
  const S t1 = static_cast<S>(hal::durationToSeconds(a1.t_us - a0.t_us));
  out.v0_n_mps = (a1.p_n_m - base.p1) / t1;
  out.accel_bias_b_mps2 = bias;
  out.v_last_n_mps = base.v_end + out.v0_n_mps;  // velocity is v0 plus the v0 = 0 run's
  out.steps = run.steps();
  return out;
}

#define IRBNAV_INSTANTIATE(S)                                                                                  \
  template VelocityBiasSolution<S> solveVelocityBias<S>(                                                       \
      const SampleHistoryBase<S>&, const StrapdownConfig&, const FixAnchor<S>&, const FixAnchor<S>&,            \
      const FixAnchor<S>&, const Vec3<S>&, const Vec3<S>&, const Vec3<S>&, double);                            \
  template VelocityBiasSolution<S> solveVelocityTwoFixes<S>(const SampleHistoryBase<S>&, const StrapdownConfig&, \
                                                            const FixAnchor<S>&, const FixAnchor<S>&,          \
                                                            const Vec3<S>&, const Vec3<S>&);
IRBNAV_INSTANTIATE(float)
IRBNAV_INSTANTIATE(double)
#undef IRBNAV_INSTANTIATE

}  // namespace irbnav::core
