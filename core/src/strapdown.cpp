// Strapdown integration (see strapdown.hpp for the contract and docs/decisions/0003 for the derivation).
//
// Rate model over [0, Δt]: ω(τ) = a + b τ/Δt, f(τ) = c + d τ/Δt with a = ω0, b = ω1 - ω0, c = f0,
// d = f1 - f0. The body rotation since the start is θ(τ) = a τ + b τ²/(2Δt) to first order, and
// C_b0b(τ) ≈ I + [θ(τ)]× + [θ(τ)]×²/2. Integrating term by term:
//   Δθ = (a + b/2) Δt + (ω0 × ω1) Δt²/12                     (Bortz coning term, exact for linear ω)
//   Δv = (c + d/2) Δt + Δt² (a×c/2 + a×d/3 + b×c/6 + b×d/8) + ω̄×(ω̄×f̄) Δt³/6
//   Δs = c Δt²/2 + d Δt²/6 + Δt³ (a×c/6 + a×d/12 + b×c/24 + b×d/40)
// Increment model (constant rate over an interval, Ignagni's two-sample corrections across intervals):
//   Δθ = Δθ_k + Δθ_{k-1} × Δθ_k / 12
//   Δv = Δv_k + Δθ_k × Δv_k / 2 + Δθ_k × (Δθ_k × Δv_k) / 6 + (Δθ_{k-1} × Δv_k + Δv_{k-1} × Δθ_k) / 12
// (the two-sample sculling term equals the linear-rate model's (Δt²/12)(a×d - b×c) exactly; the
// second-order rotation term matters under coning: without it 3.9e-3 m/s/min at 1 Hz, 0.1 rad)
//   Δs = Δv_k Δt/2 + (Δθ_k × Δv_k) Δt/6
#include "irbnav/core/strapdown.hpp"

#include <algorithm>
#include <cmath>

#include "irbnav/core/so3.hpp"

namespace irbnav::core {

namespace {

bool allFinite(const std::array<double, 3>& a) {
  return std::isfinite(a[0]) && std::isfinite(a[1]) && std::isfinite(a[2]);
}

/// The attitude update of propagate(), shared with the attitude-only steps so both give the same bits.
template <typename S>
Quat<S> rotateBy(const Quat<S>& q_nb, const Vec3<S>& dtheta_b_rad) {
  return (q_nb * expQuat<S>(dtheta_b_rad)).normalized();
}

// Bias Jacobians of the increments (the increments are linear in the specific force, so exactly):
// with the accelerometer bias b subtracted, Δv(f - b) = Δv(f) - J_dv b and Δs(f - b) = Δs(f) - J_ds b.
// Rates (the terms of incrementFromRates that carry c = f0, since d = f1 - f0 does not see b):
//   J_dv = Δt I + Δt² ([a]×/2 + [b]×/6) + [ω̄]×² Δt³/6,   J_ds = Δt²/2 I + Δt³ ([a]×/6 + [b]×/24)
template <typename S>
void rateBiasJacobians(const Vec3<S>& omega0, const Vec3<S>& omega1, S dt, Mat3<S>* j_dv, Mat3<S>* j_ds) {
  const Vec3<S> b = omega1 - omega0;
  const Mat3<S> ha = hat<S>(omega0);
  const Mat3<S> hb = hat<S>(b);
  const Mat3<S> hm = hat<S>(omega0 + b / S(2));
  const S dt2 = dt * dt;
  const S dt3 = dt2 * dt;
  *j_dv = Mat3<S>::Identity() * dt + (ha / S(2) + hb / S(6)) * dt2 + hm * hm * (dt3 / S(6));
  *j_ds = Mat3<S>::Identity() * (dt2 / S(2)) + (ha / S(6) + hb / S(24)) * dt3;
}

// Increments (Δv = raw·r - b·len, the previous interval's Δv' = raw' - b·len'), from incrementFromDeltas:
//   J_dv = len (I + [θ]×/2 + [θ]×²/6 + [θ']×/12) - len' [θ]×/12,   J_ds = len (len/2 I + [θ]× len/6)
// with the [θ']× and len' terms only when the two-sample corrections apply (prev_dtheta given).
template <typename S>
void incrementBiasJacobians(const Vec3<S>& dtheta, S len, const Vec3<S>* prev_dtheta, S prev_len, Mat3<S>* j_dv,
                            Mat3<S>* j_ds) {
  const Mat3<S> ht = hat<S>(dtheta);
  Mat3<S> per_dv = Mat3<S>::Identity() + ht / S(2) + ht * ht / S(6);
  if (prev_dtheta != nullptr) per_dv += hat<S>(*prev_dtheta) / S(12);
  *j_dv = per_dv * len;
  if (prev_dtheta != nullptr) *j_dv -= ht * (prev_len / S(12));
  *j_ds = (Mat3<S>::Identity() * (len / S(2)) + ht * (len / S(6))) * len;
}

template <typename S>
Vec3<S> lerp(const Vec3<S>& x0, const Vec3<S>& x1, double r) {
  return x0 + static_cast<S>(r) * (x1 - x0);
}

}  // namespace

bool isValidSample(const hal::ImuSample& s) {
  switch (s.kind) {
    case hal::ImuKind::kRate: return allFinite(s.f_b_mps2) && allFinite(s.omega_b_radps);
    case hal::ImuKind::kIncrement: return s.dt_us > 0 && allFinite(s.dv_b_mps) && allFinite(s.dtheta_b_rad);
  }
  return false;
}

template <typename S>
Vec3<S> rotationFromRates(const Vec3<S>& omega0_radps, const Vec3<S>& omega1_radps, S dt_s) {
  const Vec3<S> omega_mean = omega0_radps + (omega1_radps - omega0_radps) / S(2);
  return omega_mean * dt_s + omega0_radps.cross(omega1_radps) * (dt_s * dt_s / S(12));
}

template <typename S>
BodyIncrement<S> incrementFromRates(const Vec3<S>& omega0_radps, const Vec3<S>& f0_mps2,
                                    const Vec3<S>& omega1_radps, const Vec3<S>& f1_mps2, S dt_s) {
  const Vec3<S>& a = omega0_radps;
  const Vec3<S> b = omega1_radps - omega0_radps;
  const Vec3<S>& c = f0_mps2;
  const Vec3<S> d = f1_mps2 - f0_mps2;
  // Each cross product once, each series coefficient (1/n · Δt^k) a scalar: multiplications, no division.
  const Vec3<S> ac = a.cross(c);
  const Vec3<S> ad = a.cross(d);
  const Vec3<S> bc = b.cross(c);
  const Vec3<S> bd = b.cross(d);
  const S dt2 = dt_s * dt_s;
  const S dt3 = dt2 * dt_s;
  const S half_dt = dt_s * S(0.5);
  const Vec3<S> omega_mean = a + b * S(0.5);
  const Vec3<S> f_mean = c + d * S(0.5);
  BodyIncrement<S> inc;
  inc.dt_s = dt_s;
  inc.dtheta_b_rad = rotationFromRates<S>(omega0_radps, omega1_radps, dt_s);
  inc.dv_b_mps = f_mean * dt_s + ac * (dt2 * S(0.5)) + ad * (dt2 * S(1.0 / 3.0)) + bc * (dt2 * S(1.0 / 6.0)) +
                 bd * (dt2 * S(0.125)) + omega_mean.cross(omega_mean.cross(f_mean)) * (dt3 * S(1.0 / 6.0));
  inc.ds_b_m = c * (dt_s * half_dt) + d * (dt2 * S(1.0 / 6.0)) + ac * (dt3 * S(1.0 / 6.0)) +
               ad * (dt3 * S(1.0 / 12.0)) + bc * (dt3 * S(1.0 / 24.0)) + bd * (dt3 * S(1.0 / 40.0));
  return inc;
}

template <typename S>
BodyIncrement<S> incrementFromDeltas(const Vec3<S>& dtheta_rad, const Vec3<S>& dv_mps, S dt_s,
                                     const Vec3<S>* prev_dtheta_rad, const Vec3<S>* prev_dv_mps) {
  BodyIncrement<S> inc;
  inc.dt_s = dt_s;
  const Vec3<S> rot = dtheta_rad.cross(dv_mps);
  inc.dtheta_b_rad = dtheta_rad;
  inc.dv_b_mps = dv_mps + rot / S(2) + dtheta_rad.cross(rot) / S(6);
  if (prev_dtheta_rad != nullptr && prev_dv_mps != nullptr) {
    inc.dtheta_b_rad += prev_dtheta_rad->cross(dtheta_rad) / S(12);
    inc.dv_b_mps += (prev_dtheta_rad->cross(dv_mps) + prev_dv_mps->cross(dtheta_rad)) / S(12);
  }
  inc.ds_b_m = dv_mps * (dt_s / S(2)) + rot * (dt_s / S(6));
  return inc;
}

template <typename S>
NavState<S> propagate(const NavState<S>& s, const BodyIncrement<S>& inc, const Vec3<S>& g_n_mps2,
                      PositionIntegration position, hal::TimeUs t_end_us) {
  const Mat3<S> c_nb = s.q_nb.toRotationMatrix();
  const S dt = inc.dt_s;
  NavState<S> out;
  out.t_us = t_end_us;
  out.q_nb = rotateBy<S>(s.q_nb, inc.dtheta_b_rad);
  out.v_n_mps = s.v_n_mps + c_nb * inc.dv_b_mps + g_n_mps2 * dt;
  if (position == PositionIntegration::kPolynomial) {
    out.p_n_m = s.p_n_m + s.v_n_mps * dt + c_nb * inc.ds_b_m + g_n_mps2 * (dt * dt / S(2));
  } else {
    out.p_n_m = s.p_n_m + (s.v_n_mps + out.v_n_mps) * (dt / S(2));
  }
  return out;
}

template <typename S>
Strapdown<S>::Strapdown(const StrapdownConfig& config)
    : config_(config), g_n_mps2_(S(0), S(0), static_cast<S>(-gravityMagnitudeMps2(config.gravity))) {}

template <typename S>
void Strapdown<S>::reset(const NavState<S>& state) {
  state_ = state;
  if (has_prev_ && prev_t_us_ > state.t_us) has_prev_ = false;
}

template <typename S>
void Strapdown<S>::remember(const hal::ImuSample& s) {
  has_prev_ = true;
  prev_kind_ = s.kind;
  prev_t_us_ = s.t_meas_us;
  if (s.kind == hal::ImuKind::kRate) {
    prev_gyro_ = toVec3<S>(s.omega_b_radps);
    prev_accel_ = toVec3<S>(s.f_b_mps2);
    prev_dt_us_ = 0;
  } else {
    prev_gyro_ = toVec3<S>(s.dtheta_b_rad);
    prev_accel_ = toVec3<S>(s.dv_b_mps);
    prev_dt_us_ = s.dt_us;
  }
}

template <typename S>
hal::Status Strapdown<S>::step(const hal::ImuSample& sample) {
  if (!isValidSample(sample)) return hal::Status::kInvalidSample;
  if (state_.t_us == hal::kTimeUnknownUs || sample.t_meas_us == state_.t_us) {
    state_.t_us = sample.t_meas_us;
    remember(sample);
    return hal::Status::kPrimed;
  }
  if (sample.t_meas_us < state_.t_us) return hal::Status::kTimeNotIncreasing;
  const hal::Status st = integrate(sample, sample.t_meas_us);
  if (st == hal::Status::kOk || st == hal::Status::kGap) remember(sample);
  return st;
}

template <typename S>
hal::Status Strapdown<S>::stepTo(const hal::ImuSample& next, hal::TimeUs t_end_us) {
  if (!isValidSample(next)) return hal::Status::kInvalidSample;
  if (state_.t_us == hal::kTimeUnknownUs) return hal::Status::kTimeNotIncreasing;
  if (t_end_us == state_.t_us) return hal::Status::kOk;
  if (t_end_us < state_.t_us || t_end_us > next.t_meas_us) return hal::Status::kTimeNotIncreasing;
  return integrate(next, t_end_us);
}

template <typename S>
hal::Status Strapdown<S>::integrate(const hal::ImuSample& next, hal::TimeUs t_end_us) {
  return next.kind == hal::ImuKind::kRate ? integrateRate(next, t_end_us) : integrateIncrement(next, t_end_us);
}

template <typename S>
hal::Status Strapdown<S>::integrateRate(const hal::ImuSample& next, hal::TimeUs t_end_us) {
  const hal::TimeUs t0 = state_.t_us;
  const hal::TimeUs tn = next.t_meas_us;
  const Vec3<S> gyro_n = toVec3<S>(next.omega_b_radps);
  const Vec3<S> accel_n = toVec3<S>(next.f_b_mps2);
  Vec3<S> gyro0 = gyro_n;  // no usable previous sample: hold `next` back to t0
  Vec3<S> accel0 = accel_n;
  if (has_prev_ && prev_kind_ == hal::ImuKind::kRate && prev_t_us_ <= t0) {
    const hal::DurationUs span = tn - prev_t_us_;
    if (span > config_.max_gap_us) return coastAcrossGap(t_end_us);
    const double r = static_cast<double>(t0 - prev_t_us_) / static_cast<double>(span);
    gyro0 = lerp(prev_gyro_, gyro_n, r);
    accel0 = lerp(prev_accel_, accel_n, r);
  } else if (tn - t0 > config_.max_gap_us) {
    return coastAcrossGap(t_end_us);
  }
  Vec3<S> gyro1 = gyro_n;
  Vec3<S> accel1 = accel_n;
  if (t_end_us != tn) {
    const double r = static_cast<double>(t_end_us - t0) / static_cast<double>(tn - t0);
    gyro1 = lerp(gyro0, gyro_n, r);
    accel1 = lerp(accel0, accel_n, r);
  }
  const Vec3<S>& bg = corrections_.gyro_drift_b_radps;
  const Vec3<S>& ba = corrections_.accel_bias_b_mps2;
  const S dt_s = static_cast<S>(hal::durationToSeconds(t_end_us - t0));
  const Vec3<S> omega0 = gyro0 - bg;
  const Vec3<S> omega1 = gyro1 - bg;
  if (outputs_ == StrapdownOutputs::kAttitudeOnly) {
    state_.q_nb = rotateBy<S>(state_.q_nb, rotationFromRates<S>(omega0, omega1, dt_s));
    state_.t_us = t_end_us;
    return hal::Status::kOk;
  }
  if (outputs_ == StrapdownOutputs::kBiasSensitivity) {
    Mat3<S> j_dv;
    Mat3<S> j_ds;
    rateBiasJacobians<S>(omega0, omega1, dt_s, &j_dv, &j_ds);
    advanceSensitivity(j_dv, j_ds, dt_s);
  }
  const BodyIncrement<S> inc = incrementFromRates<S>(omega0, accel0 - ba, omega1, accel1 - ba, dt_s);
  state_ = propagate<S>(state_, inc, g_n_mps2_, config_.position, t_end_us);
  return hal::Status::kOk;
}

template <typename S>
hal::Status Strapdown<S>::integrateIncrement(const hal::ImuSample& next, hal::TimeUs t_end_us) {
  const hal::TimeUs t0 = state_.t_us;
  const hal::TimeUs t_start = next.t_meas_us - next.dt_us;
  if (t_start - t0 > config_.max_gap_us) return coastAcrossGap(t_end_us);
  // Constant rate over the sample's interval: any sub-interval's increment is rate × length. Time before
  // the sample's interval (a reset earlier than t_start, within max_gap) is covered by the same rate.
  const double len_s = hal::durationToSeconds(t_end_us - t0);
  const double r = static_cast<double>(t_end_us - t0) / static_cast<double>(next.dt_us);
  const S len = static_cast<S>(len_s);
  const Vec3<S> dtheta = toVec3<S>(next.dtheta_b_rad) * static_cast<S>(r) - corrections_.gyro_drift_b_radps * len;
  const Vec3<S> dv = toVec3<S>(next.dv_b_mps) * static_cast<S>(r) - corrections_.accel_bias_b_mps2 * len;
  const bool whole = (t0 == t_start && t_end_us == next.t_meas_us);
  const bool adjacent = has_prev_ && prev_kind_ == hal::ImuKind::kIncrement && prev_t_us_ == t_start;
  const bool two_sample = whole && adjacent;
  const S prev_len = two_sample ? static_cast<S>(hal::durationToSeconds(prev_dt_us_)) : S(0);
  const Vec3<S> prev_dtheta = two_sample ? Vec3<S>(prev_gyro_ - corrections_.gyro_drift_b_radps * prev_len)
                                         : Vec3<S>::Zero();
  if (outputs_ == StrapdownOutputs::kAttitudeOnly) {
    Vec3<S> rot = dtheta;  // the Δθ of incrementFromDeltas
    if (two_sample) rot += prev_dtheta.cross(dtheta) / S(12);
    state_.q_nb = rotateBy<S>(state_.q_nb, rot);
    state_.t_us = t_end_us;
    return hal::Status::kOk;
  }
  if (outputs_ == StrapdownOutputs::kBiasSensitivity) {
    Mat3<S> j_dv;
    Mat3<S> j_ds;
    incrementBiasJacobians<S>(dtheta, len, two_sample ? &prev_dtheta : nullptr, prev_len, &j_dv, &j_ds);
    advanceSensitivity(j_dv, j_ds, len);
  }
  BodyIncrement<S> inc;
  if (two_sample) {
    const Vec3<S> prev_dv = prev_accel_ - corrections_.accel_bias_b_mps2 * prev_len;
    inc = incrementFromDeltas<S>(dtheta, dv, len, &prev_dtheta, &prev_dv);
  } else {
    inc = incrementFromDeltas<S>(dtheta, dv, len, nullptr, nullptr);
  }
  state_ = propagate<S>(state_, inc, g_n_mps2_, config_.position, t_end_us);
  return hal::Status::kOk;
}

template <typename S>
hal::Status Strapdown<S>::coastAcrossGap(hal::TimeUs t_end_us) {
  // p += v Δt over the coasted part (no specific force is known: no Δv); the sensitivity to the bias
  // follows the same model (dp/db += dv/db Δt).
  const hal::DurationUs coast_us = std::min<hal::DurationUs>(t_end_us - state_.t_us, config_.max_coast_us);
  if (coast_us > 0 && outputs_ != StrapdownOutputs::kAttitudeOnly) {
    const S dt_s = static_cast<S>(hal::durationToSeconds(coast_us));
    state_.p_n_m += state_.v_n_mps * dt_s;
    if (outputs_ == StrapdownOutputs::kBiasSensitivity) advanceSensitivity(Mat3<S>::Zero(), Mat3<S>::Zero(), dt_s);
  }
  state_.t_us = t_end_us;
  return hal::Status::kGap;
}

template <typename S>
void Strapdown<S>::advanceSensitivity(const Mat3<S>& j_dv, const Mat3<S>& j_ds, S dt_s) {
  // v_k = v + C Δv(f - b) + g Δt and p_k as in propagate(), differentiated in b at the step's start attitude.
  const Mat3<S> c_nb = state_.q_nb.toRotationMatrix();
  const Mat3<S> dv_new = sensitivity_.dv_db - c_nb * j_dv;
  if (config_.position == PositionIntegration::kPolynomial) {
    sensitivity_.dp_db += sensitivity_.dv_db * dt_s - c_nb * j_ds;
  } else {
    sensitivity_.dp_db += (sensitivity_.dv_db + dv_new) * (dt_s / S(2));
  }
  sensitivity_.dv_db = dv_new;
}

#define IRBNAV_INSTANTIATE_STRAPDOWN(S)                                                                   \
  template Vec3<S> rotationFromRates<S>(const Vec3<S>&, const Vec3<S>&, S);                               \
  template BodyIncrement<S> incrementFromRates<S>(const Vec3<S>&, const Vec3<S>&, const Vec3<S>&,          \
                                                  const Vec3<S>&, S);                                    \
  template BodyIncrement<S> incrementFromDeltas<S>(const Vec3<S>&, const Vec3<S>&, S, const Vec3<S>*,      \
                                                   const Vec3<S>*);                                      \
  template NavState<S> propagate<S>(const NavState<S>&, const BodyIncrement<S>&, const Vec3<S>&,           \
                                    PositionIntegration, hal::TimeUs);                                    \
  template class Strapdown<S>;

IRBNAV_INSTANTIATE_STRAPDOWN(float)
IRBNAV_INSTANTIATE_STRAPDOWN(double)
#undef IRBNAV_INSTANTIATE_STRAPDOWN

}  // namespace irbnav::core
