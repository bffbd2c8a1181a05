// The error-state filter (error_state_filter.hpp has the model; docs/eskf.md the derivation and tuning).
#include "irbnav/core/error_state_filter.hpp"

#include <algorithm>
#include <cmath>

#include "irbnav/core/horizontal_radius.hpp"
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
ErrorStateFilter<S>::ErrorStateFilter(const FilterConfig& config) : config_(config) {
  s_.strapdown = Strapdown<S>(config.strapdown);
}

template <typename S>
void ErrorStateFilter<S>::clear() {
  s_ = FilterState<S>{};
  s_.strapdown = Strapdown<S>(config_.strapdown);
  p_.setZero();
}

template <typename S>
void ErrorStateFilter<S>::primeSample(const hal::ImuSample& sample) {
  s_.strapdown.forgetSamples();
  NavState<S> prime;
  prime.t_us = sample.t_meas_us;
  s_.strapdown.reset(prime);
  s_.strapdown.step(sample);  // at the state's own time: only remembered
}

template <typename S>
hal::Status ErrorStateFilter<S>::initialise(const hal::AbsoluteFix& fix) {
  if (!fix.has_attitude) return hal::Status::kInvalidSample;
  NavState<S> x;
  x.t_us = fix.t_meas_us;
  x.q_nb = Quat<S>(static_cast<S>(fix.q_nb[0]), static_cast<S>(fix.q_nb[1]), static_cast<S>(fix.q_nb[2]),
                   static_cast<S>(fix.q_nb[3]))
               .normalized();
  x.p_n_m = toVec3<S>(fix.p_n_m);
  x.p_n_m -= referencePositionN(x) - x.p_n_m;  // the IMU's point: the fix's less R_nb l_b
  Strapdown<S>& sd = s_.strapdown;
  sd.reset(x);
  sd.setCorrections(ImuCorrections<S>{});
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
  // A fresh start but for the strapdown's sample memory (the interpolation's left end).
  FilterState<S> fresh;
  fresh.strapdown = sd;
  fresh.initialised = true;
  s_ = fresh;
  return hal::Status::kOk;
}

template <typename S>
hal::Status ErrorStateFilter<S>::predict(const hal::ImuSample& sample) {
  const NavState<S> before = s_.strapdown.state();
  const hal::Status st = s_.strapdown.step(sample);
  accumulate(before, st, sample);
  return st;
}

template <typename S>
hal::Status ErrorStateFilter<S>::predictTo(const hal::ImuSample& next, hal::TimeUs t_us) {
  const NavState<S> before = s_.strapdown.state();
  const hal::Status st = s_.strapdown.stepTo(next, t_us);
  accumulate(before, st, next);
  return st;
}

template <typename S>
void ErrorStateFilter<S>::accumulate(const NavState<S>& before, hal::Status st, const hal::ImuSample& sample) {
  if (!s_.initialised || before.t_us == hal::kTimeUnknownUs) return;
  const Strapdown<S>& sd = s_.strapdown;
  const hal::DurationUs dt_us = sd.state().t_us - before.t_us;
  if (dt_us <= 0 || (st != hal::Status::kOk && st != hal::Status::kGap)) return;
  const S dt = static_cast<S>(hal::durationToSeconds(dt_us));
  CovarianceBlock<S>& block = s_.block;
  block.c_dt += before.q_nb.toRotationMatrix() * dt;
  // A gap is not integrated (the strapdown coasts the position): its block has no Δv_n (unknown: 0), and
  // the unmeasured motion's variance is added below.
  if (st == hal::Status::kOk) block.dv_n += sd.state().v_n_mps - before.v_n_mps - sd.gravityN() * dt;
  block.us += dt_us;
  if (st == hal::Status::kGap) {
    coastAtWalkingVelocity(before, dt_us);
    flushBlock();  // the coasted position's growth from the velocity error, then the unmeasured motion's
    const double dv = config_.gap_accel_mps2 * hal::durationToSeconds(dt_us);
    const double dth = config_.gap_rate_radps * hal::durationToSeconds(dt_us);
    p_.diagonal().template segment<3>(kV).array() += static_cast<S>(dv * dv);
    p_.diagonal().template segment<3>(kTh).array() += static_cast<S>(dth * dth);
  }
  if (block.us >= config_.covariance_period_us) flushBlock();
  const PedestrianConfig& pc = config_.pedestrian;
  if (!pedestrianOn(pc)) return;
  if (st == hal::Status::kGap) {
    clearTravel(s_.pedestrian);  // nothing was measured: the window starts again after the gap
  } else {
    addTravel<S>(s_.pedestrian, sd.state().p_n_m - before.p_n_m, pc);
    addHeading<S>(s_.pedestrian, before.q_nb, dt, pc);
  }
  if (pedestrianDue(s_.pedestrian, sample, dt_us, pc)) {
    flushBlock();
    applyPedestrian();
  }
}

template <typename S>
void ErrorStateFilter<S>::coastAtWalkingVelocity(const NavState<S>& before, hal::DurationUs gap_us) {
  Eigen::Matrix<S, 2, 1> v_walk;
  if (!pedestrianOn(config_.pedestrian) || !walkingVelocity(s_.pedestrian, config_.pedestrian, v_walk)) return;
  // The strapdown coasted at the last velocity, which for a swinging phone is the swing's, not the walker's.
  const hal::DurationUs coast_us = std::min<hal::DurationUs>(gap_us, config_.strapdown.max_coast_us);
  NavState<S> x = state();
  x.p_n_m.template head<2>() += (v_walk - before.v_n_mps.template head<2>()) *
                                static_cast<S>(hal::durationToSeconds(coast_us));
  s_.strapdown.reset(x);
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
  CovarianceBlock<S>& block = s_.block;
  if (block.us == 0) return;
  const S t = static_cast<S>(hal::durationToSeconds(block.us));
  // Every product in this file is fixed-size and coefficient-based (lazyProduct, or in place): Eigen's
  // blocked paths need large stack buffers (GEMM) or the heap where alloca is unavailable (the blocked
  // triangular solve), which the Cortex-M4F image cannot afford (docs/firmware.md).
  propagateBlock<S>(p_, block.c_dt, block.dv_n, t);
  const ProcessNoise& n = config_.noise;
  const PedestrianConfig& pc = config_.pedestrian;
  const double inflation = pedestrianOn(pc) ? pc.noise_inflation : 1.0;
  const auto q = [t, inflation](double density) {
    return static_cast<S>(density * density * inflation * inflation) * t;
  };
  p_.diagonal().template segment<3>(kV).array() += q(n.accel_white_mps2_per_sqrt_hz);
  const double gyro_inflation = pedestrianOn(pc) ? pc.gyro_noise_inflation : 1.0;
  p_.diagonal().template segment<3>(kTh).array() += q(n.gyro_white_radps_per_sqrt_hz * gyro_inflation);
  p_.diagonal().template segment<3>(kBa).array() += q(n.accel_bias_walk_mps2_per_sqrt_s);
  p_.diagonal().template segment<3>(kBg).array() += q(n.gyro_bias_walk_radps_per_sqrt_s);
  symmetrise();
  block = CovarianceBlock<S>{};
}

template <typename S>
Mat15<S> ErrorStateFilter<S>::covariance() const {
  ErrorStateFilter<S> copy = *this;
  copy.flushBlock();
  return copy.p_;
}

template <typename S>
S ErrorStateFilter<S>::horizontalRadius95M() const {
  if (!s_.initialised) return S(-1);
  const S t = static_cast<S>(hal::durationToSeconds(s_.block.us));
  const Eigen::Matrix<S, 2, 2> pv = p_.template block<2, 2>(kP, kV);
  const Eigen::Matrix<S, 2, 2> c =
      p_.template block<2, 2>(kP, kP) + t * (pv + pv.transpose()) + (t * t) * p_.template block<2, 2>(kV, kV);
  const S r = horizontalRadius95<S>(c(0, 0), c(0, 1), c(1, 1));
  return r < S(0) ? r : r * radiusScale();
}

template <typename S>
IntegrityFault ErrorStateFilter<S>::integrity(const IntegrityLimits& limits) const {
  if (!s_.initialised) return IntegrityFault::kNone;
  const IntegrityFault f = checkNavState<S>(state(), limits);
  return f != IntegrityFault::kNone ? f : checkCovarianceDiagonal<S, 15>(p_, limits);
}

template <typename S>
Vec3<S> ErrorStateFilter<S>::referencePositionN(const NavState<S>& x) const {
  const std::array<float, 3>& l = config_.fix_lever_arm_b_m;
  if (l[0] == 0.0f && l[1] == 0.0f && l[2] == 0.0f) return x.p_n_m;
  return x.p_n_m + x.q_nb * Vec3<S>(static_cast<S>(l[0]), static_cast<S>(l[1]), static_cast<S>(l[2]));
}

template <typename S>
UpdateResult ErrorStateFilter<S>::updatePosition(const Vec3<S>& p_n_m, double sigma_m) {
  if (!s_.initialised || !p_n_m.allFinite() || !std::isfinite(sigma_m)) return UpdateResult{};
  flushBlock();
  const double sigma_used = static_cast<double>(fixSigmaUsed<S>(s_.fix_noise, sigma_m, config_.min_sigma_pos_m));
  // The fix moved to the IMU's point by the estimated attitude: r = p_fix − (p̂_n + R̂_nb l_b).
  const Vec3<S> p_imu_n_m = p_n_m - (referencePositionN() - state().p_n_m);
  const BlockMeasurement<S> m = positionFixMeasurement<S>(state(), p_imu_n_m, sigma_used, config_);
  const S q = horizontalDistance2<S>(m.r.template head<2>(), p_.template block<2, 2>(kP, kP), m.sigma);
  learnRadiusScale<S>(s_.radius, q, config_.radius_learning_fixes);
  const double k_teach = config_.fix_huber_k > 0.0 ? config_.fix_huber_k : 3.0;
  const bool teaches = config_.fix_noise_learning_fixes > 0 && q <= static_cast<S>(2.0 * k_teach * k_teach);
  const UpdateResult out = fuse(AidId::kPositionFix, m, positionFixGate(config_));
  const bool fused = out.outcome == UpdateOutcome::kApplied || out.outcome == UpdateOutcome::kForced;
  if (fused && teaches) {
    learnFixNoise<S>(s_.fix_noise, (p_n_m - referencePositionN()).template head<2>(), p_.template block<2, 2>(kP, kP),
                     static_cast<S>(std::fmax(sigma_m, config_.min_sigma_pos_m)), config_.fix_noise_learning_fixes);
  }
  if (fused && config_.pedestrian.walking_speed) learnWalkingSpeed<S>(state(), p_, s_.pedestrian, config_.pedestrian);
  if (fused && config_.pedestrian.walking_direction) {
    learnWalkingDirection<S>(state(), p_, s_.pedestrian, config_.pedestrian);
  }
  return out;
}

template <typename S>
UpdateResult ErrorStateFilter<S>::updateAttitude(const Quat<S>& q_nb, double sigma_rad) {
  if (!s_.initialised || !q_nb.coeffs().allFinite() || !std::isfinite(sigma_rad)) return UpdateResult{};
  flushBlock();
  const BlockMeasurement<S> m = attitudeFixMeasurement<S>(state(), q_nb, sigma_rad, config_);
  const UpdateResult out = fuse(AidId::kAttitudeFix, m, attitudeFixGate(config_));
  if (out.reset) resetAttitude(q_nb, m.sigma);
  return out;
}

template <typename S>
void ErrorStateFilter<S>::resetAttitude(const Quat<S>& q_nb, S sigma_rad) {
  NavState<S> x = state();
  x.q_nb = q_nb.normalized();
  s_.strapdown.reset(x);
  const S var_v = static_cast<S>(config_.init_sigma_vel_mps * config_.init_sigma_vel_mps);
  for (const int k : {kV, kTh}) {
    p_.template middleRows<3>(k).setZero();
    p_.template middleCols<3>(k).setZero();
  }
  p_.template block<3, 3>(kV, kV) = Mat3<S>::Identity() * var_v;
  p_.template block<3, 3>(kTh, kTh) = Mat3<S>::Identity() * (sigma_rad * sigma_rad);
}

template <typename S>
template <typename M>
UpdateResult ErrorStateFilter<S>::fuse(AidId id, const M& m, const AidGate& gate) {
  Vec15<S> dx = Vec15<S>::Zero();
  const UpdateResult out = fuseMeasurement<S>(p_, m, gate, s_.aid[static_cast<std::size_t>(id)], dx);
  // A measurement handed back for a reset fused nothing: the caller resets, nothing is injected.
  const bool fused = out.outcome == UpdateOutcome::kApplied || out.outcome == UpdateOutcome::kForced;
  if (fused && !out.reset) inject(dx);
  return out;
}

template <typename S>
void ErrorStateFilter<S>::inject(const Vec15<S>& dx) {
  // Inject the error into the nominal state, then reset the attitude block (Solà §7.2.5).
  Strapdown<S>& sd = s_.strapdown;
  NavState<S> x = sd.state();
  x.p_n_m += dx.template segment<3>(kP);
  x.v_n_mps += dx.template segment<3>(kV);
  const Vec3<S> dth = dx.template segment<3>(kTh);
  x.q_nb = (expQuat<S>(dth) * x.q_nb).normalized();
  sd.reset(x);
  ImuCorrections<S> c = sd.corrections();
  c.accel_bias_b_mps2 += dx.template segment<3>(kBa);
  c.gyro_drift_b_radps += dx.template segment<3>(kBg);
  sd.setCorrections(c);
  correctTravel<S>(s_.pedestrian, dx.template segment<3>(kV), config_.pedestrian);
  if (config_.pedestrian.walking_direction) correctHeading<S>(s_.pedestrian, dth.z());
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
  out.state = s_;
  std::size_t n = 0;
  for (int j = 0; j < 15; ++j) {
    for (int i = 0; i <= j; ++i) out.p_upper[n++] = p_(i, j);
  }
}

template <typename S>
void ErrorStateFilter<S>::restore(const FilterSnapshot<S>& in) {
  s_ = in.state;
  std::size_t n = 0;
  for (int j = 0; j < 15; ++j) {
    for (int i = 0; i <= j; ++i) {
      p_(i, j) = in.p_upper[n];
      p_(j, i) = in.p_upper[n++];
    }
  }
}

template <typename S>
void ErrorStateFilter<S>::applyPedestrian() {
  const PedestrianConfig& pc = config_.pedestrian;
  const AidGate none{};
  const bool stands = standing(s_.pedestrian, pc);
  if (stands) fuse(AidId::kStandstill, standstillMeasurement<S>(state(), pc), none);
  const bool steady = pedestrianSteady(s_.pedestrian, pc);
  if (steady && pc.level_walking) fuse(AidId::kLevelWalking, levelWalkingMeasurement<S>(state(), pc), none);
  // The window's mean velocity holds for a swinging phone too; the instantaneous one does not.
  const bool speed_holds = steady || speedWindowSlots(pc) > 0;
  // A carrying mode may turn a source off (σ 0: modeValue).
  RowMeasurement<S> speed;
  if (!stands && speed_holds && pc.walking_speed &&
      walkingSpeedMeasurement<S>(state(), s_.pedestrian, pc, speed) && speed.sigma > S(0)) {
    fuse(AidId::kWalkingSpeed, speed, none);
  }
  RowMeasurement<S> across;
  if (!stands && speed_holds && pc.walking_direction &&
      walkingDirectionMeasurement<S>(state(), s_.pedestrian, pc, across) && across.sigma > S(0)) {
    fuse(AidId::kWalkingDirection, across, none);
  }
}

template class ErrorStateFilter<float>;
template class ErrorStateFilter<double>;

}  // namespace irbnav::core
