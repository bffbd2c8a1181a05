#include "irbnav/core/step_detector.hpp"

#include <cmath>

#include "irbnav/core/sample_rates.hpp"

namespace irbnav::core {

namespace {

template <typename S>
S weight(hal::DurationUs dt_us, hal::DurationUs tau_us) {
  return static_cast<S>(std::fmin(1.0, static_cast<double>(dt_us) / static_cast<double>(tau_us)));
}

/// The peak just ended (the bounce fell below 0): a step unless it follows the previous one too closely.
template <typename S>
bool confirmPeak(StepWindow<S>& win, const StepDetectorConfig& config) {
  const hal::TimeUs t = win.peak_t_us;
  win.peak_mps2 = S(-1);
  win.peak_t_us = hal::kTimeUnknownUs;
  if (win.last_step_t_us != hal::kTimeUnknownUs) {
    const hal::DurationUs interval_us = t - win.last_step_t_us;
    if (interval_us < config.min_interval_us) return false;
    if (interval_us <= config.max_interval_us) {
      const S iv = static_cast<S>(hal::durationToSeconds(interval_us));
      win.interval_s = win.interval_s > S(0) ? win.interval_s + static_cast<S>(config.cadence_rate) * (iv - win.interval_s)
                                             : iv;
    } else {
      win.interval_s = S(0);  // the walker had stopped: the cadence starts again
    }
  }
  win.last_step_t_us = t;
  ++win.steps;
  return true;
}

}  // namespace

template <typename S>
bool updateSteps(StepWindow<S>& win, S f, hal::TimeUs t_us, hal::DurationUs dt_us, const StepDetectorConfig& config) {
  if (!std::isfinite(f) || dt_us < 0) return false;
  if (!win.started || dt_us == 0 || dt_us > config.max_gap_us) {  // the means start at this sample
    win.fast_mps2 = f;
    win.slow_mps2 = f;
    win.power_mps4 = S(0);
    win.peak_mps2 = S(-1);
    win.peak_t_us = hal::kTimeUnknownUs;
    win.interval_s = S(0);
    win.started = true;
    return false;
  }
  win.fast_mps2 += weight<S>(dt_us, config.fast_tau_us) * (f - win.fast_mps2);
  win.slow_mps2 += weight<S>(dt_us, config.slow_tau_us) * (f - win.slow_mps2);
  const S b = win.fast_mps2 - win.slow_mps2;
  win.power_mps4 += weight<S>(dt_us, config.rms_tau_us) * (b * b - win.power_mps4);
  const S threshold = std::fmax(static_cast<S>(config.threshold_floor_mps2),
                                static_cast<S>(config.threshold_rms) * std::sqrt(win.power_mps4));
  if (b > threshold) {
    if (b > win.peak_mps2) {
      win.peak_mps2 = b;
      win.peak_t_us = t_us;
    }
    return false;
  }
  return win.peak_mps2 >= S(0) && b < S(0) && confirmPeak(win, config);
}

template <typename S>
S cadenceHz(const StepWindow<S>& win, hal::TimeUs t_us, const StepDetectorConfig& config) {
  if (win.interval_s <= S(0) || win.last_step_t_us == hal::kTimeUnknownUs) return S(0);
  if (t_us - win.last_step_t_us > config.max_interval_us) return S(0);
  return S(1) / win.interval_s;
}

template <typename S>
void StepDetector<S>::clear() {
  window_ = StepWindow<S>{};
  t_last_us_ = hal::kTimeUnknownUs;
}

template <typename S>
bool StepDetector<S>::update(const hal::ImuSample& s) {
  Vec3<S> f, w;
  if (!sampleRates(s, f, w) || !std::isfinite(f.x()) || !std::isfinite(f.y()) || !std::isfinite(f.z())) return false;
  if (t_last_us_ != hal::kTimeUnknownUs && s.t_meas_us <= t_last_us_) return false;
  const hal::DurationUs dt_us = t_last_us_ == hal::kTimeUnknownUs ? 0 : s.t_meas_us - t_last_us_;
  t_last_us_ = s.t_meas_us;
  return updateSteps(window_, f.norm(), s.t_meas_us, dt_us, config_);
}

#define IRBNAV_STEP_DETECTOR(S)                                                                            \
  template bool updateSteps(StepWindow<S>&, S, hal::TimeUs, hal::DurationUs, const StepDetectorConfig&); \
  template S cadenceHz(const StepWindow<S>&, hal::TimeUs, const StepDetectorConfig&);                     \
  template class StepDetector<S>;
IRBNAV_STEP_DETECTOR(float)
IRBNAV_STEP_DETECTOR(double)
#undef IRBNAV_STEP_DETECTOR

}  // namespace irbnav::core
