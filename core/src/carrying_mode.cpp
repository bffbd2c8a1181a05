#include "irbnav/core/carrying_mode.hpp"

#include <cmath>

namespace irbnav::core {

const char* carryingModeName(CarryingMode m) {
  switch (m) {
    case CarryingMode::kSteady: return "steady";
    case CarryingMode::kAtEar: return "at-ear";
    case CarryingMode::kSwinging: return "swinging";
    case CarryingMode::kUnknown: break;
  }
  return "unknown";
}

template <typename S>
void CarryingModeDetector<S>::clear() {
  mean_f_b_mps2_.setZero();
  mean_f_mps2_ = mean_f2_mps4_ = mean_w2_radps2_ = S(0);
  t_last_us_ = hal::kTimeUnknownUs;
  filled_us_ = 0;
  mode_ = CarryingMode::kUnknown;
}

template <typename S>
CarryingMode CarryingModeDetector<S>::update(const hal::ImuSample& s) {
  Vec3<S> f = toVec3<S>(s.f_b_mps2);
  Vec3<S> w = toVec3<S>(s.omega_b_radps);
  if (s.kind == hal::ImuKind::kIncrement) {
    if (s.dt_us <= 0) return mode_;
    const S inv_dt = S(1) / static_cast<S>(hal::durationToSeconds(s.dt_us));
    f = toVec3<S>(s.dv_b_mps) * inv_dt;
    w = toVec3<S>(s.dtheta_b_rad) * inv_dt;
  }
  if (!f.allFinite() || !w.allFinite()) return mode_;
  if (t_last_us_ != hal::kTimeUnknownUs && s.t_meas_us <= t_last_us_) return mode_;
  const hal::DurationUs dt_us = t_last_us_ == hal::kTimeUnknownUs ? 0 : s.t_meas_us - t_last_us_;
  t_last_us_ = s.t_meas_us;
  const S fn = f.norm();
  if (filled_us_ == 0 || dt_us > config_.max_gap_us) {  // the first sample of a window: the means start at it
    mean_f_b_mps2_ = f;
    mean_f_mps2_ = fn;
    mean_f2_mps4_ = fn * fn;
    mean_w2_radps2_ = w.squaredNorm();
    filled_us_ = 1;
    mode_ = CarryingMode::kUnknown;
    return mode_;
  }
  const S a = static_cast<S>(std::fmin(1.0, static_cast<double>(dt_us) / static_cast<double>(config_.tau_us)));
  mean_f_b_mps2_ += a * (f - mean_f_b_mps2_);
  mean_f_mps2_ += a * (fn - mean_f_mps2_);
  mean_f2_mps4_ += a * (fn * fn - mean_f2_mps4_);
  mean_w2_radps2_ += a * (w.squaredNorm() - mean_w2_radps2_);
  if (filled_us_ < 2 * config_.tau_us) filled_us_ += dt_us;
  mode_ = filled_us_ >= 2 * config_.tau_us ? classify() : CarryingMode::kUnknown;
  return mode_;
}

template <typename S>
S CarryingModeDetector<S>::gyroRmsRadps() const {
  return std::sqrt(mean_w2_radps2_);
}

template <typename S>
S CarryingModeDetector<S>::accelStdMps2() const {
  return std::sqrt(std::fmax(mean_f2_mps4_ - mean_f_mps2_ * mean_f_mps2_, S(0)));
}

template <typename S>
Vec3<S> CarryingModeDetector<S>::forceDirectionB() const {
  const S n = mean_f_b_mps2_.norm();
  return n > S(0) ? Vec3<S>(mean_f_b_mps2_ / n) : Vec3<S>::Zero();
}

template <typename S>
CarryingMode CarryingModeDetector<S>::classify() const {
  if (gyroRmsRadps() > static_cast<S>(config_.swinging_gyro_rms_radps) ||
      accelStdMps2() > static_cast<S>(config_.swinging_accel_std_mps2)) {
    return CarryingMode::kSwinging;
  }
  const Vec3<S> u = forceDirectionB().cwiseAbs();
  const S axis = static_cast<S>(config_.ear_min_axis);
  if (u.x() > axis && u.y() > axis && u.z() < static_cast<S>(config_.ear_max_z)) return CarryingMode::kAtEar;
  return CarryingMode::kSteady;
}

template class CarryingModeDetector<float>;
template class CarryingModeDetector<double>;

}  // namespace irbnav::core
