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
  speed_samples_ = 0;
  gated_in_a_row_[0] = gated_in_a_row_[1] = 0;
  initialised_ = true;
  return hal::Status::kOk;
}

template <typename S>
hal::Status ErrorStateFilter<S>::predict(const hal::ImuSample& sample) {
  const NavState<S> before = sd_.state();
  const hal::Status st = sd_.step(sample);
  accumulate(before, st);
  return st;
}

template <typename S>
hal::Status ErrorStateFilter<S>::predictTo(const hal::ImuSample& next, hal::TimeUs t_us) {
  const NavState<S> before = sd_.state();
  const hal::Status st = sd_.stepTo(next, t_us);
  accumulate(before, st);
  return st;
}

template <typename S>
void ErrorStateFilter<S>::accumulate(const NavState<S>& before, hal::Status st) {
  if (!initialised_ || before.t_us == hal::kTimeUnknownUs) return;
  const hal::DurationUs dt_us = sd_.state().t_us - before.t_us;
  if (dt_us <= 0 || (st != hal::Status::kOk && st != hal::Status::kGap)) return;
  const S dt = static_cast<S>(hal::durationToSeconds(dt_us));
  block_c_dt_ += before.q_nb.toRotationMatrix() * dt;
  // A gap is held, not integrated: its block grows the covariance by the noise only (Δv_n unknown: 0).
  if (st == hal::Status::kOk) block_dv_n_ += sd_.state().v_n_mps - before.v_n_mps - sd_.gravityN() * dt;
  block_us_ += dt_us;
  if (block_us_ >= config_.covariance_period_us) flushBlock();
  since_pedestrian_us_ += dt_us;
  if (since_pedestrian_us_ >= config_.pedestrian.period_us &&
      (config_.pedestrian.level_walking || config_.pedestrian.walking_speed)) {
    since_pedestrian_us_ = 0;
    flushBlock();
    applyPedestrian();
  }
}

template <typename S>
Mat15<S> ErrorStateFilter<S>::blockTransition(const Mat3<S>& sum_c_dt, const Vec3<S>& dv_n, S t) {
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
void ErrorStateFilter<S>::flushBlock() {
  if (block_us_ == 0) return;
  const S t = static_cast<S>(hal::durationToSeconds(block_us_));
  const Mat15<S> f = blockTransition(block_c_dt_, block_dv_n_, t);
  const Mat15<S> fp = f * p_;
  p_.noalias() = fp * f.transpose();
  const ProcessNoise& n = config_.noise;
  const auto q = [t](double density) { return static_cast<S>(density * density) * t; };
  p_.diagonal().template segment<3>(kV).array() += q(n.accel_white_mps2_per_sqrt_hz);
  p_.diagonal().template segment<3>(kTh).array() += q(n.gyro_white_radps_per_sqrt_hz);
  p_.diagonal().template segment<3>(kBa).array() += q(n.accel_bias_walk_mps2_per_sqrt_s);
  p_.diagonal().template segment<3>(kBg).array() += q(n.gyro_bias_walk_radps_per_sqrt_s);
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
  const Mat3<S> s_inv = llt.solve(Mat3<S>::Identity());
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
  const Eigen::Matrix<S, 15, 3> gain = p_.template middleCols<3>(k) * s_inv;  // K = P Hᵀ S⁻¹
  const Vec15<S> dx = gain * r;
  Mat15<S> ikh = Mat15<S>::Identity();
  ikh.template middleCols<3>(k) -= gain;  // I - K H, H selecting the block k
  const Mat15<S> a = ikh * p_;
  p_.noalias() = a * ikh.transpose();
  p_.noalias() += (gain * gain.transpose()) * r2;
  p_ = ((p_ + p_.transpose()) / S(2)).eval();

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
  p_.template middleRows<3>(kTh) = (g * p_.template middleRows<3>(kTh)).eval();
  p_.template middleCols<3>(kTh) = (p_.template middleCols<3>(kTh) * g.transpose()).eval();
}

template <typename S>
void ErrorStateFilter<S>::updateScalar(const Eigen::Matrix<S, 1, 15>& h, S r, S sigma) {
  const S r2 = sigma * sigma;
  const Vec15<S> ph = p_ * h.transpose();
  const S s = h.dot(ph) + r2;
  if (!(s > S(0))) return;
  const Vec15<S> gain = ph / s;
  Mat15<S> ikh = Mat15<S>::Identity();
  ikh.noalias() -= gain * h;
  const Mat15<S> a = ikh * p_;
  p_.noalias() = a * ikh.transpose();
  p_.noalias() += (gain * gain.transpose()) * r2;
  p_ = ((p_ + p_.transpose()) / S(2)).eval();
  inject(gain * r);
}

template <typename S>
void ErrorStateFilter<S>::applyPedestrian() {
  const PedestrianConfig& pc = config_.pedestrian;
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
