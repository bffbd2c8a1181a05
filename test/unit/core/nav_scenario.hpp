#pragma once
// A navigation scenario for the navigator tests: a synthetic IMU with a known accelerometer bias and gyro
// drift added, fixes sampled from the truth at a fixed interval, and an arrival time for each fix from a
// latency pattern. run() drives a Navigator through a NavLoop on a virtual clock (the newest sample's time),
// recording the real-time output at every sample. Test code: it allocates freely.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "irbnav/core/fix_history.hpp"
#include "irbnav/core/fix_queue.hpp"
#include "irbnav/core/nav_loop.hpp"
#include "irbnav/core/navigator.hpp"
#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/synthetic_motion.hpp"

namespace irbnav::test {

struct ScenarioSpec {
  core::SyntheticMotion motion = core::SyntheticMotion::handheldWalk();
  hal::ImuKind kind = hal::ImuKind::kRate;
  hal::DurationUs period_us = 10'000;
  double duration_s = 20.0;
  double fix_interval_s = 1.0;
  double first_fix_s = 0.5;
  Eigen::Vector3d accel_bias_b_mps2{0.05, -0.03, 0.08};
  Eigen::Vector3d gyro_drift_b_radps{0.01, -0.02, 0.015};
  bool fix_attitude = true;
};

struct ScenarioFix {
  hal::AbsoluteFix fix;
};

class Scenario {
 public:
  explicit Scenario(const ScenarioSpec& spec)
      : spec_(spec), imu_(spec.motion, spec.period_us, spec.kind, core::kStandardGravityMps2) {
    const auto n = static_cast<std::int64_t>(spec.duration_s * 1e6 / static_cast<double>(spec.period_us));
    for (std::int64_t k = spec.kind == hal::ImuKind::kRate ? 0 : 1; k <= n; ++k) {
      hal::ImuSample s = imu_.sample(k);
      for (unsigned i = 0; i < 3; ++i) {
        if (s.kind == hal::ImuKind::kRate) {
          s.f_b_mps2[i] += spec.accel_bias_b_mps2[i];
          s.omega_b_radps[i] += spec.gyro_drift_b_radps[i];
        } else {
          s.dv_b_mps[i] += spec.accel_bias_b_mps2[i] * hal::durationToSeconds(s.dt_us);
          s.dtheta_b_rad[i] += spec.gyro_drift_b_radps[i] * hal::durationToSeconds(s.dt_us);
        }
      }
      samples_.push_back(s);
    }
    std::uint32_t seq = 0;
    for (double t = spec.first_fix_s; t < spec.duration_s - 1e-9; t += spec.fix_interval_s) {
      const hal::TimeUs tc = hal::secondsToDuration(t);
      const core::MotionTruth tr = spec.motion.at(hal::durationToSeconds(tc), core::kStandardGravityMps2);
      hal::AbsoluteFix f;
      f.t_meas_us = tc;
      f.t_rx_us = tc;
      f.p_n_m = {tr.p_n_m.x(), tr.p_n_m.y(), tr.p_n_m.z()};
      f.has_attitude = spec.fix_attitude;
      f.q_nb = {tr.q_nb.w(), tr.q_nb.x(), tr.q_nb.y(), tr.q_nb.z()};
      f.sequence = seq++;
      fixes_.push_back(f);
    }
  }

  const std::vector<hal::ImuSample>& samples() const { return samples_; }
  std::vector<hal::AbsoluteFix>& fixes() { return fixes_; }
  const ScenarioSpec& spec() const { return spec_; }
  core::MotionTruth truthAt(hal::TimeUs t) const {
    return spec_.motion.at(hal::durationToSeconds(t), core::kStandardGravityMps2);
  }

  /// Sets every fix's arrival time to capture + latency(index).
  void setLatency(const std::function<hal::DurationUs(std::size_t)>& latency) {
    for (std::size_t i = 0; i < fixes_.size(); ++i) fixes_[i].t_rx_us = fixes_[i].t_meas_us + latency(i);
  }

  /// Fixes in arrival order (stable for equal arrival times: capture order).
  std::vector<hal::AbsoluteFix> byArrival() const {
    std::vector<hal::AbsoluteFix> out = fixes_;
    std::stable_sort(out.begin(), out.end(),
                     [](const hal::AbsoluteFix& a, const hal::AbsoluteFix& b) { return a.t_rx_us < b.t_rx_us; });
    return out;
  }

 private:
  ScenarioSpec spec_;
  core::SyntheticImu imu_;
  std::vector<hal::ImuSample> samples_;
  std::vector<hal::AbsoluteFix> fixes_;
};

/// One navigator with its histories and queue, sized for the tests (100 Hz, up to 5 s latency).
template <typename S, std::size_t NSamples = 2048, std::size_t NFixes = 32, std::size_t NQueue = 16>
struct NavRig {
  core::SampleHistory<S, NSamples> samples;
  core::FixHistory<S, NFixes> fixes;
  core::FixQueue<NQueue> queue;
  core::Navigator<S> nav;
  core::NavLoop<S> loop;
  std::vector<core::NavOutput<S>> outputs;  // the real-time output after each sample

  explicit NavRig(const core::NavigatorConfig& cfg = core::NavigatorConfig{},
                  const core::NavLoopConfig& loop_cfg = core::NavLoopConfig{})
      : nav(cfg, samples, fixes), loop(nav, queue, loop_cfg) {
    queue.setHorizon(hal::DurationUs{8} * hal::kUsPerS);
  }

  /// Feeds every sample; after each, pushes the fixes that have arrived by then into the queue and runs
  /// one loop step at the sample's time (the virtual clock). `until_us` stops early.
  void run(const std::vector<hal::ImuSample>& imu, const std::vector<hal::AbsoluteFix>& by_arrival,
           hal::TimeUs until_us = INT64_MAX, bool record = true) {
    std::size_t next_fix = next_fix_;
    for (std::size_t k = next_sample_; k < imu.size() && imu[k].t_meas_us <= until_us; ++k) {
      nav.onImu(imu[k]);
      const hal::TimeUs now = imu[k].t_meas_us;
      while (next_fix < by_arrival.size() && by_arrival[next_fix].t_rx_us <= now) queue.push(by_arrival[next_fix++]);
      loop.step(now);
      if (record) outputs.push_back(nav.output());
      next_sample_ = k + 1;
    }
    next_fix_ = next_fix;
  }

 private:
  std::size_t next_sample_ = 0;
  std::size_t next_fix_ = 0;
};

}  // namespace irbnav::test
