#pragma once
// A navigation scenario for the navigator tests: a synthetic IMU with a known accelerometer bias and gyro
// drift added, fixes sampled from the truth at a fixed interval, and an arrival time for each fix from a
// latency pattern. run() drives a Navigator (or the FilterNavigator) through a NavLoop on a virtual clock (the newest sample's time),
// recording the real-time output at every sample. Test code: it allocates freely.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <vector>

#include "irbnav/core/filter_navigator.hpp"
#include "irbnav/core/fix_history.hpp"
#include "irbnav/core/fix_queue.hpp"
#include "irbnav/core/nav_loop.hpp"
#include "irbnav/core/navigator.hpp"
#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/sensor_error_model.hpp"
#include "irbnav/core/so3.hpp"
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
  double fix_sigma_pos_m = 0.0;    ///< Gaussian noise added to each fix (and stated in it), per axis.
  double fix_sigma_att_rad = 0.0;
  std::uint64_t noise_seed = 7;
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
    core::Pcg32 rng(spec.noise_seed);
    for (double t = spec.first_fix_s; t < spec.duration_s - 1e-9; t += spec.fix_interval_s) {
      const hal::TimeUs tc = hal::secondsToDuration(t);
      const core::MotionTruth tr = spec.motion.at(hal::durationToSeconds(tc), core::kStandardGravityMps2);
      hal::AbsoluteFix f;
      f.t_meas_us = tc;
      f.t_rx_us = tc;
      f.p_n_m = {tr.p_n_m.x(), tr.p_n_m.y(), tr.p_n_m.z()};
      f.has_attitude = spec.fix_attitude;
      f.q_nb = {tr.q_nb.w(), tr.q_nb.x(), tr.q_nb.y(), tr.q_nb.z()};
      if (spec.fix_sigma_pos_m > 0.0) {
        for (double& x : f.p_n_m) x += spec.fix_sigma_pos_m * rng.gaussian();
        f.sigma_pos_m = spec.fix_sigma_pos_m;
      }
      if (spec.fix_sigma_att_rad > 0.0) {
        const Eigen::Vector3d e(rng.gaussian(), rng.gaussian(), rng.gaussian());
        const Eigen::Quaterniond q = core::expQuat<double>(e * spec.fix_sigma_att_rad) * tr.q_nb;
        f.q_nb = {q.w(), q.x(), q.y(), q.z()};
        f.sigma_att_rad = spec.fix_sigma_att_rad;
      }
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

/// Feeds every sample to rig.nav; after each, pushes the fixes that have arrived by then into rig.queue and
/// runs one loop step at the sample's time (the virtual clock). `until_us` stops early; a later call goes on.
template <typename Rig>
void runRig(Rig& rig, const std::vector<hal::ImuSample>& imu, const std::vector<hal::AbsoluteFix>& by_arrival,
            hal::TimeUs until_us, bool record) {
  for (std::size_t k = rig.next_sample; k < imu.size() && imu[k].t_meas_us <= until_us; ++k) {
    rig.nav.onImu(imu[k]);
    const hal::TimeUs now = imu[k].t_meas_us;
    while (rig.next_fix < by_arrival.size() && by_arrival[rig.next_fix].t_rx_us <= now) {
      rig.queue.push(by_arrival[rig.next_fix++]);
    }
    rig.loop.step(now);
    if (record) rig.outputs.push_back(rig.nav.output());
    rig.next_sample = k + 1;
  }
}

/// One navigator with its histories and queue, sized for the tests (100 Hz, up to 5 s latency).
template <typename S, std::size_t NSamples = 2048, std::size_t NFixes = 32, std::size_t NQueue = 16>
struct NavRig {
  core::SampleHistory<S, NSamples> samples;
  core::FixHistory<S, NFixes> fixes;
  core::FixQueue<NQueue> queue;
  core::Navigator<S> nav;
  core::NavLoop<S> loop;
  std::vector<core::NavOutput<S>> outputs;  // the real-time output after each sample
  std::size_t next_sample = 0;
  std::size_t next_fix = 0;

  explicit NavRig(const core::NavigatorConfig& cfg = core::NavigatorConfig{},
                  const core::NavLoopConfig& loop_cfg = core::NavLoopConfig{})
      : nav(cfg, samples, fixes), loop(nav, queue, loop_cfg) {
    queue.setHorizon(hal::DurationUs{8} * hal::kUsPerS);
  }

  void run(const std::vector<hal::ImuSample>& imu, const std::vector<hal::AbsoluteFix>& by_arrival,
           hal::TimeUs until_us = INT64_MAX, bool record = true) {
    runRig(*this, imu, by_arrival, until_us, record);
  }
};

/// The error-state filter's navigator in the same loop, with its checkpoints.
template <typename S, std::size_t NSamples = 2048, std::size_t NFixes = 32, std::size_t NCheckpoints = 32>
struct FilterRig {
  core::SampleHistory<S, NSamples> samples;
  core::FixHistory<S, NFixes> fixes;
  core::CheckpointHistory<S, NCheckpoints> checkpoints;
  core::FixQueue<16> queue;
  core::FilterNavigator<S> nav;
  core::NavLoop<S, core::FilterNavigator<S>> loop;
  std::vector<core::NavOutput<S>> outputs;
  std::size_t next_sample = 0;
  std::size_t next_fix = 0;

  explicit FilterRig(const core::FilterNavigatorConfig& cfg = core::FilterNavigatorConfig{},
                     const core::NavLoopConfig& loop_cfg = core::NavLoopConfig{})
      : nav(cfg, samples, fixes, checkpoints), loop(nav, queue, loop_cfg) {
    queue.setHorizon(hal::DurationUs{8} * hal::kUsPerS);
  }

  void run(const std::vector<hal::ImuSample>& imu, const std::vector<hal::AbsoluteFix>& by_arrival,
           hal::TimeUs until_us = INT64_MAX, bool record = true) {
    runRig(*this, imu, by_arrival, until_us, record);
  }
};

}  // namespace irbnav::test
