#pragma once
/// @file
/// StepDetector: the walker's steps from the accelerometer alone (docs/eskf.md, "Steps"). A foot's strike
/// lifts the body, and the phone carried with it, once a step: the specific force's magnitude |f_b| rises
/// above its local mean by a metre per second squared or so. The rule:
///   - the bounce b = m_fast − m_slow, exponential means of |f_b| over fast_tau_us (50 ms: the strike's
///     shape, not the sensor's noise) and slow_tau_us (1 s: gravity and the slow changes), each sample
///     weighted by its interval;
///   - a peak is the highest b while b stays above the threshold, max(threshold_floor_mps2, threshold_rms ×
///     the rms of b over rms_tau_us): the floor keeps a standing walker's tremor out, the rms term the
///     second, weaker bounce of a strike out;
///   - the peak is a step once b has fallen below 0 again, unless it comes within min_interval_us of the
///     previous step (a double bounce of one strike);
///   - the cadence is the exponential mean (rate cadence_rate) of the intervals between consecutive steps
///     shorter than max_interval_us; a longer one (the walker stopped) and a gap in the samples restart it.
/// On a phone swinging in the hand, the arm's swing dominates |f_b| with one bounce a swing, so the steps
/// counted are the swings (two steps each). On the 24 Tyrex walks the count matches the bounces the motion
/// capture saw (docs/accuracy.md, "Steps").
/// The window is a plain struct (StepWindow) advanced by updateSteps, so a filter can carry it in its
/// checkpoints; StepDetector wraps it with the samples' timing. Never allocates, never throws, never reads
/// a clock. Float and double are instantiated. Time: int64 µs.

#include <cstdint>

#include "irbnav/core/types.hpp"
#include "irbnav/hal/imu_sample.hpp"

namespace irbnav::core {

struct StepDetectorConfig {
  hal::DurationUs fast_tau_us = 50'000;
  hal::DurationUs slow_tau_us = 1'000'000;
  hal::DurationUs rms_tau_us = 2'000'000;
  double threshold_rms = 1.0;
  double threshold_floor_mps2 = 0.6;
  hal::DurationUs min_interval_us = 350'000;
  hal::DurationUs max_interval_us = 2'000'000;
  hal::DurationUs max_gap_us = 200'000;  ///< A longer interval between samples starts the window again.
  double cadence_rate = 0.3;
};

/// The detector's memory (plain: a filter's checkpoints can hold it).
template <typename S>
struct StepWindow {
  S fast_mps2 = S(0);     ///< |f_b| over fast_tau_us.
  S slow_mps2 = S(0);     ///< |f_b| over slow_tau_us.
  S power_mps4 = S(0);    ///< The bounce's square over rms_tau_us.
  S peak_mps2 = S(-1);    ///< The current peak's bounce; < 0: none.
  hal::TimeUs peak_t_us = hal::kTimeUnknownUs;
  hal::TimeUs last_step_t_us = hal::kTimeUnknownUs;
  S interval_s = S(0);    ///< The mean interval between steps; 0: not known.
  std::uint32_t steps = 0;
  bool started = false;
};

/// Adds one sample's specific-force magnitude |f_b| (m/s²), true at t_us, dt_us after the previous one (0
/// for the first; longer than max_gap_us starts the window again). True when a step is confirmed at this
/// sample; its time is then win.last_step_t_us (the peak's, a few tens of ms before t_us).
template <typename S>
bool updateSteps(StepWindow<S>& win, S f_norm_mps2, hal::TimeUs t_us, hal::DurationUs dt_us,
                 const StepDetectorConfig& config);
/// The cadence at t_us, steps per second: 1 / the mean interval while the last step is within
/// max_interval_us of t_us, else 0 (standing, or not yet known).
template <typename S>
S cadenceHz(const StepWindow<S>& win, hal::TimeUs t_us, const StepDetectorConfig& config);

template <typename S>
class StepDetector {
 public:
  explicit StepDetector(const StepDetectorConfig& config = {}) : config_(config) {}
  /// One sample (rates or increments, by t_meas_us); a sample not after the previous one, or not finite,
  /// changes nothing. True when it confirms a step (lastStepUs()).
  bool update(const hal::ImuSample& sample);
  std::uint32_t steps() const { return window_.steps; }
  hal::TimeUs lastStepUs() const { return window_.last_step_t_us; }
  S cadenceHz(hal::TimeUs t_us) const { return core::cadenceHz(window_, t_us, config_); }
  const StepWindow<S>& window() const { return window_; }
  void clear();

 private:
  StepDetectorConfig config_;
  StepWindow<S> window_{};
  hal::TimeUs t_last_us_ = hal::kTimeUnknownUs;
};

}  // namespace irbnav::core
