#include "irbnav/core/velocity_bias_estimator.hpp"

#include <Eigen/SVD>
#include <cmath>

#include "irbnav/core/segment_runner.hpp"

namespace irbnav::core {

template <typename S>
void VelocitySolver<S>::begin(const FixAnchor<S>& a0, const FixAnchor<S>& a1, const Vec3<S>& drift01,
                              const Vec3<S>& drift12, const Vec3<S>& bias) {
  *this = VelocitySolver<S>{};
  a0_ = a0;
  a1_ = a1;
  drift01_ = drift01;
  drift12_ = drift12;
  bias_ = bias;
}

template <typename S>
void VelocitySolver<S>::beginThree(const FixAnchor<S>& a0, const FixAnchor<S>& a1, const FixAnchor<S>& a2,
                                   const Vec3<S>& drift01, const Vec3<S>& drift12, const Vec3<S>& fallback_bias,
                                   double max_condition) {
  begin(a0, a1, drift01, drift12, fallback_bias);
  three_ = true;
  a2_ = a2;
  max_condition_ = max_condition;
}

template <typename S>
void VelocitySolver<S>::beginTwo(const FixAnchor<S>& a0, const FixAnchor<S>& a1, const Vec3<S>& drift01,
                                 const Vec3<S>& bias) {
  begin(a0, a1, drift01, drift01, bias);
}

// The window integrates from a0 with v0 = 0 and (three fixes) b = 0: drift01 to a1 (attitude reset there
// if it has one), drift12 to a2. Three fixes carry the bias sensitivity (one pass gives P1, P2 and B1, B2);
// everything else follows by affinity: v0 adds v0·(t - t0) to p and v0 to v, b adds ∂/∂b · b.
template <typename S>
bool VelocitySolver<S>::work(SegmentRunner<S>& run, std::uint64_t max_steps, std::uint64_t* spent) {
  while (leg_ != Leg::kDone) {
    if (!started_) {
      NavState<S> s0;
      s0.t_us = a0_.t_us;
      s0.p_n_m = a0_.p_n_m;
      s0.q_nb = a0_.q_nb;
      run.setOutputs(three_ ? StrapdownOutputs::kBiasSensitivity : StrapdownOutputs::kFull);
      run.start(s0, ImuCorrections<S>{three_ ? Vec3<S>::Zero() : bias_, drift01_});
      started_ = true;
    }
    const std::uint64_t before = run.steps();
    const auto progress = run.advanceBy(leg_ == Leg::kFirst ? a1_.t_us : a2_.t_us, max_steps,
                                        [](const NavState<S>&, std::size_t) {});
    const std::uint64_t used = run.steps() - before;
    *spent += used;
    out_.steps += used;
    max_steps = used < max_steps ? max_steps - used : 0;
    if (progress == SegmentRunner<S>::Progress::kMore) return false;
    window_.covered = progress == SegmentRunner<S>::Progress::kReached && window_.covered;
    window_.v_end = run.state().v_n_mps;
    window_.dv_end_db = run.strapdown().biasSensitivity().dv_db;
    if (leg_ == Leg::kFirst) {
      window_.p1 = run.state().p_n_m;
      window_.dp1_db = run.strapdown().biasSensitivity().dp_db;
      if (!three_) {
        leg_ = Leg::kDone;
        break;
      }
      if (a1_.has_attitude) {
        NavState<S> st = run.state();
        st.q_nb = a1_.q_nb;
        run.resetState(st);
      }
      run.setCorrections(ImuCorrections<S>{Vec3<S>::Zero(), drift12_});
      leg_ = Leg::kSecond;
    } else {
      window_.p2 = run.state().p_n_m;
      window_.dp2_db = run.strapdown().biasSensitivity().dp_db;
      leg_ = Leg::kDone;
    }
    if (leg_ != Leg::kDone && max_steps == 0) return false;
  }
  if (three_) {
    solveThree();
  } else {
    solveTwo();
  }
  return true;
}

template <typename S>
void VelocitySolver<S>::solveThree() {
  using Mat6 = Eigen::Matrix<S, 6, 6>;
  using Vec6 = Eigen::Matrix<S, 6, 1>;
  const Window& base = window_;
  out_.covered = base.covered;
  const S t1 = static_cast<S>(hal::durationToSeconds(a1_.t_us - a0_.t_us));
  const S t2 = static_cast<S>(hal::durationToSeconds(a2_.t_us - a0_.t_us));
  Mat6 a;
  a.template block<3, 3>(0, 0) = Mat3<S>::Identity() * t1;
  a.template block<3, 3>(3, 0) = Mat3<S>::Identity() * t2;
  a.template block<3, 3>(0, 3) = base.dp1_db;  // = -B1
  a.template block<3, 3>(3, 3) = base.dp2_db;  // = -B2
  Vec6 rhs;
  rhs.template head<3>() = a1_.p_n_m - base.p1;
  rhs.template tail<3>() = a2_.p_n_m - base.p2;
  const Eigen::JacobiSVD<Mat6> svd(a, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto sv = svd.singularValues();
  out_.condition = sv(5) > S(0) ? static_cast<double>(sv(0) / sv(5)) : INFINITY;
  Vec6 x = svd.solve(rhs);
  if (!(out_.condition <= max_condition_) || !x.allFinite()) {
    // Keep the bias; least squares for the velocity over the same six equations.
    out_.ill_conditioned = true;
    const Vec3<S> p1 = base.p1 - (a.template block<3, 3>(0, 3) * -bias_);
    const Vec3<S> p2 = base.p2 - (a.template block<3, 3>(3, 3) * -bias_);
    // min |T1 v - (a1 - p1)|² + |T2 v - (a2 - p2)|²  →  v = (T1 r1 + T2 r2) / (T1² + T2²)
    x.template head<3>() = (t1 * (a1_.p_n_m - p1) + t2 * (a2_.p_n_m - p2)) / (t1 * t1 + t2 * t2);
    x.template tail<3>() = bias_;
  }
  out_.v0_n_mps = x.template head<3>();
  out_.accel_bias_b_mps2 = x.template tail<3>();
  out_.v_last_n_mps = base.v_end + out_.v0_n_mps + base.dv_end_db * out_.accel_bias_b_mps2;
}

template <typename S>
void VelocitySolver<S>::solveTwo() {
  out_.covered = window_.covered;
  const S t1 = static_cast<S>(hal::durationToSeconds(a1_.t_us - a0_.t_us));
  out_.v0_n_mps = (a1_.p_n_m - window_.p1) / t1;
  out_.accel_bias_b_mps2 = bias_;
  out_.v_last_n_mps = window_.v_end + out_.v0_n_mps;  // velocity is v0 plus the v0 = 0 run's
}

template <typename S>
VelocityBiasSolution<S> solveVelocityBias(const SampleHistoryBase<S>& history, const StrapdownConfig& strapdown,
                                          const FixAnchor<S>& a0, const FixAnchor<S>& a1, const FixAnchor<S>& a2,
                                          const Vec3<S>& drift01, const Vec3<S>& drift12,
                                          const Vec3<S>& fallback_bias, double max_condition) {
  SegmentRunner<S> run(history, strapdown);
  VelocitySolver<S> solver;
  solver.beginThree(a0, a1, a2, drift01, drift12, fallback_bias, max_condition);
  std::uint64_t spent = 0;
  solver.work(run, UINT64_MAX, &spent);
  return solver.solution();
}

template <typename S>
VelocityBiasSolution<S> solveVelocityTwoFixes(const SampleHistoryBase<S>& history, const StrapdownConfig& strapdown,
                                              const FixAnchor<S>& a0, const FixAnchor<S>& a1, const Vec3<S>& drift01,
                                              const Vec3<S>& bias) {
  SegmentRunner<S> run(history, strapdown);
  VelocitySolver<S> solver;
  solver.beginTwo(a0, a1, drift01, bias);
  std::uint64_t spent = 0;
  solver.work(run, UINT64_MAX, &spent);
  return solver.solution();
}

#define IRBNAV_INSTANTIATE(S)                                                                                  \
  template class VelocitySolver<S>;                                                                            \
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
