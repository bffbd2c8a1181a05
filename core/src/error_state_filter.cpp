// The error-state filter (error_state_filter.hpp has the model; docs/eskf.md the derivation and tuning).
#include "irbnav/core/error_state_filter.hpp"

#include <Eigen/Cholesky>  // LLT of the 3×3 innovation covariance (fixed size: no heap)
#include <cmath>

#include "irbnav/core/so3.hpp"

namespace irbnav::core {

namespace {

constexpr int kP = 0;   // δp rows
constexpr int kV = 3;   // δv
constexpr int kTh = 6;  // δθ
constexpr int kBa = 9;  // δb_a
constexpr int kBg = 12; // δb_g

double meanSquare(const std::array<double, 3>& a) { return (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) / 3.0; }

}  // namespace

ProcessNoise processNoiseFromGrade(const SensorGrade& g, double inflation) {
  ProcessNoise n;
  const double sqrt_f = std::sqrt(g.reference_rate_hz);
  n.accel_white_mps2_per_sqrt_hz = inflation * std::sqrt(meanSquare(g.accel_white_mps2)) / sqrt_f;
  n.gyro_white_radps_per_sqrt_hz = inflation * std::sqrt(meanSquare(g.gyro_white_radps)) / sqrt_f;
  n.accel_bias_walk_mps2_per_sqrt_s =
      inflation * g.accel_instability_mps2 * std::sqrt(2.0 / g.instability_tau_s);
  n.gyro_bias_walk_radps_per_sqrt_s =
      inflation * g.gyro_instability_radps * std::sqrt(2.0 / g.instability_tau_s);
  return n;
}

template <typename S>
ErrorStateFilter<S>::ErrorStateFilter(const FilterConfig& config) : config_(config), sd_(config.strapdown) {}

template <typename S>
void ErrorStateFilter<S>::clear() {
  sd_ = Strapdown<S>(config_.strapdown);
  p_.setZero();
  initialised_ = false;
  block_c_dt_.setZero();
  block_dv_n_.setZero();
  block_us_ = 0;
  gated_in_a_row_[0] = gated_in_a_row_[1] = 0;
  since_pedestrian_us_ = 0;
  walking_speed_mps_ = S(0);
  gyro_power_radps2_ = S(0);
  pedestrian_paused_ = 0;
  speed_samples_ = 0;
}

template <typename S>
void ErrorStateFilter<S>::primeSample(const hal::ImuSample& sample) {
  sd_.forgetSamples();
  NavState<S> prime;
  prime.t_us = sample.t_meas_us;
  sd_.reset(prime);
  sd_.step(sample);  // at the state's own time: only remembered
}

template <typename S>
hal::Status ErrorStateFilter<S>::initialise(const hal::AbsoluteFix& fix) {
  if (!fix.has_attitude) return hal::Status::kInvalidSample;
  NavState<S> s;
  s.t_us = fix.t_meas_us;
  s.p_n_m = toVec3<S>(fix.p_n_m);
  s.q_nb = Quat<S>(static_cast<S>(fix.q_nb[0]), static_cast<S>(fix.q_nb[1]), static_cast<S>(fix.q_nb[2]),
                   static_cast<S>(fix.q_nb[3]))
               .normalized();
  sd_.reset(s);
  sd_.setCorrections(ImuCorrections<S>{});
  const double sp = std::fmax(fix.sigma_pos_m, config_.min_sigma_pos_m);
  const double sa = fix.sigma_att_rad > 0.0 ? std::fmax(fix.sigma_att_rad, config_.min_sigma_att_rad)
                                            : config_.init_sigma_att_rad;
  Vec15<S> d;
  d.template segment<3>(kP).setConstant(static_cast<S>(sp * sp));
  d.template segment<3>(kV).setConstant(static_cast<S>(config_.init_sigma_vel_mps * config_.init_sigma_vel_mps));
  d.template segment<3>(kTh).setConstant(static_cast<S>(sa * sa));
  d.template segment<3>(kBa).setConstant(
      static_cast<S>(config_.init_sigma_accel_bias_mps2 * config_.init_sigma_accel_bias_mps2));
  d.template segment<3>(kBg).setConstant(
      static_cast<S>(config_.init_sigma_gyro_bias_radps * config_.init_sigma_gyro_bias_radps));
  p_ = d.asDiagonal();
  block_c_dt_.setZero();
  block_dv_n_.setZero();
  block_us_ = 0;
  since_pedestrian_us_ = 0;
  walking_speed_mps_ = S(0);
  gyro_power_radps2_ = S(0);
  pedestrian_paused_ = 0;
  speed_samples_ = 0;
  gated_in_a_row_[0] = gated_in_a_row_[1] = 0;
  initialised_ = true;
  return hal::Status::kOk;
}

template <typename S>
hal::Status ErrorStateFilter<S>::predict(const hal::ImuSample& sample) {
  const NavState<S> before = sd_.state();
  const hal::Status st = sd_.step(sample);
  accumulate(before, st, sample);
  return st;
}

template <typename S>
hal::Status ErrorStateFilter<S>::predictTo(const hal::ImuSample& next, hal::TimeUs t_us) {
  const NavState<S> before = sd_.state();
  const hal::Status st = sd_.stepTo(next, t_us);
  accumulate(before, st, next);
  return st;
}

template <typename S>
void ErrorStateFilter<S>::accumulate(const NavState<S>& before, hal::Status st, const hal::ImuSample& sample) {
  if (!initialised_ || before.t_us == hal::kTimeUnknownUs) return;
  const hal::DurationUs dt_us = sd_.state().t_us - before.t_us;
  if (dt_us <= 0 || (st != hal::Status::kOk && st != hal::Status::kGap)) return;
  const S dt = static_cast<S>(hal::durationToSeconds(dt_us));
  block_c_dt_ += before.q_nb.toRotationMatrix() * dt;
  // A gap is not integrated (the strapdown coasts the position): its block has no Δv_n (unknown: 0), and
  // the unmeasured motion's variance is added below.
  if (st == hal::Status::kOk) block_dv_n_ += sd_.state().v_n_mps - before.v_n_mps - sd_.gravityN() * dt;
  block_us_ += dt_us;
  if (st == hal::Status::kGap) {
    flushBlock();  // the coasted position's growth from the velocity error, then the unmeasured motion's
    const double dv = config_.gap_accel_mps2 * hal::durationToSeconds(dt_us);
    const double dth = config_.gap_rate_radps * hal::durationToSeconds(dt_us);
    p_.diagonal().template segment<3>(kV).array() += static_cast<S>(dv * dv);
    p_.diagonal().template segment<3>(kTh).array() += static_cast<S>(dth * dth);
  }
  if (block_us_ >= config_.covariance_period_us) flushBlock();
  const PedestrianConfig& pc = config_.pedestrian;
  if (!(pc.level_walking || pc.walking_speed)) return;
  if (pc.max_gyro_rms_radps > 0.0) {
    // The rate of this interval (raw: the bias is far below the threshold), into an exponential mean.
    double w2 = 0.0;
    for (std::size_t i = 0; i < 3; ++i) {
      const double w = sample.kind == hal::ImuKind::kRate
                           ? sample.omega_b_radps[i]
                           : sample.dtheta_b_rad[i] / hal::durationToSeconds(sample.dt_us > 0 ? sample.dt_us : dt_us);
      w2 += w * w;
    }
    const S a = static_cast<S>(std::fmin(1.0, static_cast<double>(dt_us) / static_cast<double>(pc.activity_tau_us)));
    gyro_power_radps2_ += a * (static_cast<S>(w2) - gyro_power_radps2_);
  }
  since_pedestrian_us_ += dt_us;
  if (since_pedestrian_us_ >= pc.period_us) {
    since_pedestrian_us_ = 0;
    flushBlock();
    applyPedestrian();
  }
}

template <typename S>
Mat15<S> blockTransition(const Mat3<S>& sum_c_dt, const Vec3<S>& dv_n, S t) {
  Mat15<S> f = Mat15<S>::Identity();
  const Mat3<S> dv_hat = hat<S>(dv_n);
  f.template block<3, 3>(kP, kV) = Mat3<S>::Identity() * t;
  f.template block<3, 3>(kP, kTh) = -dv_hat * (t / S(2));
  f.template block<3, 3>(kP, kBa) = -sum_c_dt * (t / S(2));
  f.template block<3, 3>(kV, kTh) = -dv_hat;
  f.template block<3, 3>(kV, kBa) = -sum_c_dt;
  f.template block<3, 3>(kTh, kBg) = -sum_c_dt;
  return f;
}

template <typename S>
void propagateBlock(Mat15<S>& p, const Mat3<S>& sum_c_dt, const Vec3<S>& dv_n, S t) {
  // Φ = I + N with N nonzero in the rows of δp, δv, δθ only (blockTransition). Rows first (M = Φ P), then
  // columns (P' = M Φᵀ), each block row updated before the rows it reads change: in place, about a
  // quarter of the dense product's work, and no 15×15 temporary (the Cortex-M4F's stack).
  const Mat3<S> a = -hat<S>(dv_n);  // Φ_vθ
  const Mat3<S> c = -sum_c_dt;      // Φ_va = Φ_θg
  const Mat3<S> ha = a * (t / S(2));  // Φ_pθ
  const Mat3<S> hc = c * (t / S(2));  // Φ_pa
  p.template middleRows<3>(kP) += t * p.template middleRows<3>(kV) +
                                  ha.lazyProduct(p.template middleRows<3>(kTh)) +
                                  hc.lazyProduct(p.template middleRows<3>(kBa));
  p.template middleRows<3>(kV) += a.lazyProduct(p.template middleRows<3>(kTh)) +
                                  c.lazyProduct(p.template middleRows<3>(kBa));
  p.template middleRows<3>(kTh) += c.lazyProduct(p.template middleRows<3>(kBg));
  p.template middleCols<3>(kP) += t * p.template middleCols<3>(kV) +
                                  p.template middleCols<3>(kTh).lazyProduct(ha.transpose()) +
                                  p.template middleCols<3>(kBa).lazyProduct(hc.transpose());
  p.template middleCols<3>(kV) += p.template middleCols<3>(kTh).lazyProduct(a.transpose()) +
                                  p.template middleCols<3>(kBa).lazyProduct(c.transpose());
  p.template middleCols<3>(kTh) += p.template middleCols<3>(kBg).lazyProduct(c.transpose());
}

template Mat15<float> blockTransition(const Mat3<float>&, const Vec3<float>&, float);
template Mat15<double> blockTransition(const Mat3<double>&, const Vec3<double>&, double);
template void propagateBlock(Mat15<float>&, const Mat3<float>&, const Vec3<float>&, float);
template void propagateBlock(Mat15<double>&, const Mat3<double>&, const Vec3<double>&, double);

template <typename S>
void ErrorStateFilter<S>::flushBlock() {
  if (block_us_ == 0) return;
  const S t = static_cast<S>(hal::durationToSeconds(block_us_));
  // Every product in this file is fixed-size and coefficient-based (lazyProduct, or in place): Eigen's
  // blocked paths need large stack buffers (GEMM) or the heap where alloca is unavailable (the blocked
  // triangular solve), which the Cortex-M4F image cannot afford (docs/firmware.md).
  propagateBlock<S>(p_, block_c_dt_, block_dv_n_, t);
  const ProcessNoise& n = config_.noise;
  const PedestrianConfig& pc = config_.pedestrian;
  const double inflation = pc.level_walking || pc.walking_speed ? pc.noise_inflation : 1.0;
  const auto q = [t, inflation](double density) {
    return static_cast<S>(density * density * inflation * inflation) * t;
  };
  p_.diagonal().template segment<3>(kV).array() += q(n.accel_white_mps2_per_sqrt_hz);
  p_.diagonal().template segment<3>(kTh).array() += q(n.gyro_white_radps_per_sqrt_hz);
  p_.diagonal().template segment<3>(kBa).array() += q(n.accel_bias_walk_mps2_per_sqrt_s);
  p_.diagonal().template segment<3>(kBg).array() += q(n.gyro_bias_walk_radps_per_sqrt_s);
  symmetrise();
  block_c_dt_.setZero();
  block_dv_n_.setZero();
  block_us_ = 0;
}

template <typename S>
Mat15<S> ErrorStateFilter<S>::covariance() const {
  ErrorStateFilter<S> copy = *this;
  copy.flushBlock();
  return copy.p_;
}

template <typename S>
IntegrityFault ErrorStateFilter<S>::integrity(const IntegrityLimits& limits) const {
  if (!initialised_) return IntegrityFault::kNone;
  const IntegrityFault f = checkNavState<S>(sd_.state(), limits);
  return f != IntegrityFault::kNone ? f : checkCovarianceDiagonal<S, 15>(p_, limits);
}

template <typename S>
UpdateResult ErrorStateFilter<S>::updatePosition(const Vec3<S>& p_n_m, double sigma_m) {
  if (!initialised_ || !p_n_m.allFinite() || !std::isfinite(sigma_m)) return UpdateResult{};
  return update3(kP, p_n_m - sd_.state().p_n_m, static_cast<S>(std::fmax(sigma_m, config_.min_sigma_pos_m)),
                 static_cast<S>(config_.gate_floor_pos_m));
}

template <typename S>
UpdateResult ErrorStateFilter<S>::updateAttitude(const Quat<S>& q_nb, double sigma_rad) {
  if (!initialised_ || !q_nb.coeffs().allFinite() || !std::isfinite(sigma_rad)) return UpdateResult{};
  const Vec3<S> r = logQuat<S>(q_nb.normalized() * sd_.state().q_nb.conjugate());
  return update3(kTh, r, static_cast<S>(std::fmax(sigma_rad, config_.min_sigma_att_rad)),
                 static_cast<S>(config_.gate_floor_att_rad));
}

template <typename S>
UpdateResult ErrorStateFilter<S>::update3(int k, const Vec3<S>& r, S sigma, S gate_floor) {
  flushBlock();
  UpdateResult out;
  const S r2 = sigma * sigma;
  const Mat3<S> s = p_.template block<3, 3>(k, k) + Mat3<S>::Identity() * r2;
  // S is symmetric positive definite; Cholesky has no absolute determinant threshold (the LU inverse's
  // 1e-5 in float rejected every attitude update: det S ≈ (1e-3 rad)⁶).
  const Eigen::LLT<Mat3<S>> llt(s);
  if (llt.info() != Eigen::Success) return out;
  // Column by column: a matrix right-hand side takes Eigen's blocked triangular solve, whose buffer is on
  // the heap where alloca is unavailable (the Cortex-M4F image); a vector one solves in place.
  Mat3<S> s_inv;
  for (int c = 0; c < 3; ++c) s_inv.col(c) = llt.solve(Vec3<S>::Unit(c));
  const Eigen::LLT<Mat3<S>> gate(s + Mat3<S>::Identity() * (gate_floor * gate_floor));
  out.mahalanobis2 = static_cast<double>(r.dot(gate.solve(r)));
  int& in_a_row = gated_in_a_row_[k == kP ? 0 : 1];
  out.outcome = UpdateOutcome::kApplied;
  if (config_.gate_chi2 > 0.0 && !(out.mahalanobis2 <= config_.gate_chi2)) {
    if (in_a_row < config_.gate_lockout) {
      ++in_a_row;
      out.outcome = UpdateOutcome::kGated;
      return out;
    }
    out.outcome = UpdateOutcome::kForced;
  }
  in_a_row = 0;
  const Eigen::Matrix<S, 15, 3> gain = p_.template middleCols<3>(k).lazyProduct(s_inv);  // K = P Hᵀ S⁻¹
  const Vec15<S> dx = gain * r;
  // Joseph form with H selecting the block k, in place (no 15×15 temporary: the stack of the Cortex-M4F
  // image): A = (I - K H) P = P - K P_k (P_k its rows k), then P' = A (I - K H)ᵀ + K R Kᵀ
  // = A - A_k Kᵀ + K R Kᵀ (A_k its columns k).
  const Eigen::Matrix<S, 3, 15> p_rows = p_.template middleRows<3>(k);
  p_.noalias() -= gain.lazyProduct(p_rows);
  const Eigen::Matrix<S, 15, 3> a_cols = p_.template middleCols<3>(k);
  p_.noalias() -= a_cols.lazyProduct(gain.transpose());
  p_.noalias() += (gain * r2).lazyProduct(gain.transpose());  // symmetrised by inject()

  inject(dx);
  const S sigma_vh = std::sqrt(std::fmax(p_(kV, kV), p_(kV + 1, kV + 1)));
  if (k == kP && config_.pedestrian.walking_speed &&
      sigma_vh < static_cast<S>(config_.pedestrian.speed_learning_max_sigma_mps)) {
    // Learn the walking speed from the filter's own horizontal speed just after the fix, when it knows it.
    const S v = sd_.state().v_n_mps.template head<2>().norm();
    const S rate = static_cast<S>(config_.pedestrian.speed_learning_rate);
    walking_speed_mps_ = speed_samples_ == 0 ? v : walking_speed_mps_ + rate * (v - walking_speed_mps_);
    ++speed_samples_;
  }
  return out;
}

template <typename S>
void ErrorStateFilter<S>::inject(const Vec15<S>& dx) {
  // Inject the error into the nominal state, then reset the attitude block (Solà §7.2.5).
  NavState<S> st = sd_.state();
  st.p_n_m += dx.template segment<3>(kP);
  st.v_n_mps += dx.template segment<3>(kV);
  const Vec3<S> dth = dx.template segment<3>(kTh);
  st.q_nb = (expQuat<S>(dth) * st.q_nb).normalized();
  sd_.reset(st);
  ImuCorrections<S> c = sd_.corrections();
  c.accel_bias_b_mps2 += dx.template segment<3>(kBa);
  c.gyro_drift_b_radps += dx.template segment<3>(kBg);
  sd_.setCorrections(c);
  const Mat3<S> g = Mat3<S>::Identity() - hat<S>(dth) / S(2);
  p_.template middleRows<3>(kTh) = g.lazyProduct(p_.template middleRows<3>(kTh)).eval();
  p_.template middleCols<3>(kTh) = p_.template middleCols<3>(kTh).lazyProduct(g.transpose()).eval();
  symmetrise();
}

template <typename S>
void ErrorStateFilter<S>::symmetrise() {
  // (a + b) / 2 is commutative and exact in the halving: the result is symmetric bit for bit, which is
  // what lets a snapshot keep the upper triangle only. In place: no 15×15 temporary on the stack.
  for (int j = 0; j < 15; ++j) {
    for (int i = 0; i < j; ++i) {
      const S m = (p_(i, j) + p_(j, i)) / S(2);
      p_(i, j) = m;
      p_(j, i) = m;
    }
  }
}

template <typename S>
void ErrorStateFilter<S>::save(FilterSnapshot<S>& out) const {
  out.strapdown = sd_;
  std::size_t n = 0;
  for (int j = 0; j < 15; ++j) {
    for (int i = 0; i <= j; ++i) out.p_upper[n++] = p_(i, j);
  }
  out.block_c_dt = block_c_dt_;
  out.block_dv_n = block_dv_n_;
  out.block_us = block_us_;
  out.since_pedestrian_us = since_pedestrian_us_;
  out.walking_speed_mps = walking_speed_mps_;
  out.gyro_power_radps2 = gyro_power_radps2_;
  out.pedestrian_paused = pedestrian_paused_;
  out.speed_samples = speed_samples_;
  out.gated_in_a_row[0] = static_cast<std::int16_t>(gated_in_a_row_[0]);  // at most gate_lockout
  out.gated_in_a_row[1] = static_cast<std::int16_t>(gated_in_a_row_[1]);
  out.initialised = initialised_;
}

template <typename S>
void ErrorStateFilter<S>::restore(const FilterSnapshot<S>& in) {
  sd_ = in.strapdown;
  std::size_t n = 0;
  for (int j = 0; j < 15; ++j) {
    for (int i = 0; i <= j; ++i) {
      p_(i, j) = in.p_upper[n];
      p_(j, i) = in.p_upper[n++];
    }
  }
  block_c_dt_ = in.block_c_dt;
  block_dv_n_ = in.block_dv_n;
  block_us_ = in.block_us;
  since_pedestrian_us_ = in.since_pedestrian_us;
  walking_speed_mps_ = in.walking_speed_mps;
  gyro_power_radps2_ = in.gyro_power_radps2;
  pedestrian_paused_ = in.pedestrian_paused;
  speed_samples_ = in.speed_samples;
  gated_in_a_row_[0] = in.gated_in_a_row[0];
  gated_in_a_row_[1] = in.gated_in_a_row[1];
  initialised_ = in.initialised;
}

template <typename S>
void ErrorStateFilter<S>::updateScalar(const Eigen::Matrix<S, 1, 15>& h, S r, S sigma) {
  const S r2 = sigma * sigma;
  const Vec15<S> ph = p_ * h.transpose();
  const S s = h.dot(ph) + r2;
  if (!(s > S(0))) return;
  const Vec15<S> gain = ph / s;
  // Joseph form in place, as in update3: A = P - K (h P) = P - K phᵀ (P symmetric), then
  // P' = A - (A hᵀ) Kᵀ + K r² Kᵀ.
  p_.noalias() -= gain * ph.transpose();
  const Vec15<S> ah = p_ * h.transpose();
  p_.noalias() -= ah * gain.transpose();
  p_.noalias() += (gain * r2) * gain.transpose();  // symmetrised by inject()
  inject(gain * r);
}

template <typename S>
void ErrorStateFilter<S>::applyPedestrian() {
  const PedestrianConfig& pc = config_.pedestrian;
  if (pc.max_gyro_rms_radps > 0.0 &&
      gyro_power_radps2_ > static_cast<S>(pc.max_gyro_rms_radps * pc.max_gyro_rms_radps)) {
    ++pedestrian_paused_;  // a swinging phone: its velocity is not the walker's
    return;
  }
  if (pc.level_walking) {
    Eigen::Matrix<S, 1, 15> h = Eigen::Matrix<S, 1, 15>::Zero();
    h(kV + 2) = S(1);
    updateScalar(h, -sd_.state().v_n_mps.z(), static_cast<S>(pc.vertical_sigma_mps));
  }
  if (pc.walking_speed && speed_samples_ >= 3) {
    const Vec3<S>& v = sd_.state().v_n_mps;
    const S speed = v.template head<2>().norm();
    if (speed > S(0.2)) {
      Eigen::Matrix<S, 1, 15> h = Eigen::Matrix<S, 1, 15>::Zero();
      h(kV) = v.x() / speed;
      h(kV + 1) = v.y() / speed;
      updateScalar(h, walking_speed_mps_ - speed, static_cast<S>(pc.speed_sigma_mps));
    }
  }
}

template class ErrorStateFilter<float>;
template class ErrorStateFilter<double>;

}  // namespace irbnav::core
