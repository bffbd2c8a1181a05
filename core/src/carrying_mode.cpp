#include "irbnav/core/carrying_mode.hpp"

#include <algorithm>
#include <cmath>

#include "irbnav/core/sample_rates.hpp"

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

namespace {

/// Entry by entry: Eigen's allFinite subtracts, which raises FE_INVALID on an infinity.
template <typename S>
bool finite3(const Vec3<S>& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

template <typename S>
CarryingMode classify(const CarryingModeWindow<S>& win, const CarryingModeConfig& config) {
  if (windowGyroRmsRadps(win) > static_cast<S>(config.swinging_gyro_rms_radps) ||
      windowAccelStdMps2(win) > static_cast<S>(config.swinging_accel_std_mps2)) {
    return CarryingMode::kSwinging;
  }
  const Vec3<S> u = windowForceDirectionB(win).cwiseAbs();
  const S axis = static_cast<S>(config.ear_min_axis);
  if (u.x() > axis && u.y() > axis && u.z() < static_cast<S>(config.ear_max_z)) return CarryingMode::kAtEar;
  return CarryingMode::kSteady;
}

}  // namespace

template <typename S>
CarryingMode updateCarryingMode(CarryingModeWindow<S>& win, const Vec3<S>& f, const Vec3<S>& w,
                                hal::DurationUs dt_us, const CarryingModeConfig& config) {
  if (!finite3(f) || !finite3(w) || dt_us < 0) return win.mode;
  const S fn = f.norm();
  if (win.filled_us == 0 || dt_us == 0 || dt_us > config.max_gap_us) {  // a window's first sample: the means start at it
    win.mean_f_b_mps2 = f;
    win.mean_f_mps2 = fn;
    win.mean_f2_mps4 = fn * fn;
    win.mean_w2_radps2 = w.squaredNorm();
    win.filled_us = 1;
    win.mode = CarryingMode::kUnknown;
    return win.mode;
  }
  const S a = static_cast<S>(std::fmin(1.0, static_cast<double>(dt_us) / static_cast<double>(config.tau_us)));
  win.mean_f_b_mps2 += a * (f - win.mean_f_b_mps2);
  win.mean_f_mps2 += a * (fn - win.mean_f_mps2);
  win.mean_f2_mps4 += a * (fn * fn - win.mean_f2_mps4);
  win.mean_w2_radps2 += a * (w.squaredNorm() - win.mean_w2_radps2);
  const hal::DurationUs full_us = 2 * config.tau_us;
  if (win.filled_us < full_us) win.filled_us = static_cast<std::int32_t>(std::min<hal::DurationUs>(win.filled_us + dt_us, full_us));
  win.mode = win.filled_us >= full_us ? classify(win, config) : CarryingMode::kUnknown;
  return win.mode;
}

template <typename S>
S windowGyroRmsRadps(const CarryingModeWindow<S>& win) {
  return std::sqrt(win.mean_w2_radps2);
}

template <typename S>
S windowAccelStdMps2(const CarryingModeWindow<S>& win) {
  return std::sqrt(std::fmax(win.mean_f2_mps4 - win.mean_f_mps2 * win.mean_f_mps2, S(0)));
}

template <typename S>
Vec3<S> windowForceDirectionB(const CarryingModeWindow<S>& win) {
  const S n = win.mean_f_b_mps2.norm();
  return n > S(0) ? Vec3<S>(win.mean_f_b_mps2 / n) : Vec3<S>::Zero();
}

template <typename S>
void CarryingModeDetector<S>::clear() {
  window_ = CarryingModeWindow<S>{};
  t_last_us_ = hal::kTimeUnknownUs;
}

template <typename S>
CarryingMode CarryingModeDetector<S>::update(const hal::ImuSample& s) {
  Vec3<S> f, w;
  if (!sampleRates(s, f, w) || !finite3(f) || !finite3(w)) return window_.mode;
  if (t_last_us_ != hal::kTimeUnknownUs && s.t_meas_us <= t_last_us_) return window_.mode;
  const hal::DurationUs dt_us = t_last_us_ == hal::kTimeUnknownUs ? 0 : s.t_meas_us - t_last_us_;
  t_last_us_ = s.t_meas_us;
  return updateCarryingMode(window_, f, w, dt_us, config_);
}

#define IRBNAV_CARRYING_MODE(S)                                                                                   \
  template CarryingMode updateCarryingMode(CarryingModeWindow<S>&, const Vec3<S>&, const Vec3<S>&, hal::DurationUs, \
                                           const CarryingModeConfig&);                                            \
  template S windowGyroRmsRadps(const CarryingModeWindow<S>&);                                                   \
  template S windowAccelStdMps2(const CarryingModeWindow<S>&);                                                   \
  template Vec3<S> windowForceDirectionB(const CarryingModeWindow<S>&);
IRBNAV_CARRYING_MODE(float)
IRBNAV_CARRYING_MODE(double)
#undef IRBNAV_CARRYING_MODE

template class CarryingModeDetector<float>;
template class CarryingModeDetector<double>;

}  // namespace irbnav::core
