// The navigator's rewind and replay (navigator.hpp; docs/navigator.md explains the timing model).
#include "irbnav/core/navigator.hpp"

#include <cmath>

#include "irbnav/core/segment_runner.hpp"
#include "irbnav/core/velocity_bias_estimator.hpp"
#include "irbnav/hal/plausibility.hpp"

namespace irbnav::core {

const char* navStatusName(NavStatus s) {
  switch (s) {
    case NavStatus::kInitialising: return "initialising";
    case NavStatus::kTracking: return "tracking";
    case NavStatus::kCoasting: return "coasting";
    case NavStatus::kLost: return "lost";
  }
  return "unknown";
}

const char* fixOutcomeName(FixOutcome o) {
  switch (o) {
    case FixOutcome::kApplied: return "applied";
    case FixOutcome::kNotYetCovered: return "not-yet-covered";
    case FixOutcome::kTooOld: return "too-old";
    case FixOutcome::kDuplicate: return "duplicate";
    case FixOutcome::kUnsupported: return "unsupported";
  }
  return "unknown";
}

template <typename S>
Navigator<S>::Navigator(const NavigatorConfig& config, SampleHistoryBase<S>& samples, FixHistoryBase<S>& fixes,
                        AttitudeHistoryBase<S>* device_attitudes)
    : config_(config),
      samples_(samples),
      fixes_(fixes),
      device_(device_attitudes),
      live_(config.strapdown),
      cursor_(config.strapdown) {}

template <typename S>
hal::Status Navigator<S>::onDeviceAttitude(const hal::AttitudeSample& sample) {
  if (device_ == nullptr) return hal::Status::kUnsupported;
  // isUnitQuaternion is false for a non-finite quaternion too (its norm is then NaN or infinite).
  if (!hal::isPlausibleTime(sample.t_meas_us) || !hal::isUnitQuaternion(sample.q_nb)) {
    ++diag_.device_attitudes_rejected;
    return hal::Status::kInvalidSample;
  }
  if (!device_->empty() && sample.t_meas_us <= device_->newestTimeUs()) {
    ++diag_.device_attitudes_rejected;
    return hal::Status::kTimeNotIncreasing;
  }
  AttitudeRecord<S> r;
  r.t_meas_us = sample.t_meas_us;
  r.q_nb = Quat<S>(static_cast<S>(sample.q_nb[0]), static_cast<S>(sample.q_nb[1]), static_cast<S>(sample.q_nb[2]),
                   static_cast<S>(sample.q_nb[3]))
               .normalized();
  device_->push(r);
  ++diag_.device_attitudes;
  return hal::Status::kOk;
}

template <typename S>
hal::Status Navigator<S>::onImu(const hal::ImuSample& sample) {
  ImuRecord<S> rec;
  const hal::Status recorded = recordImuSample<S>(samples_, sample, diag_, rec);
  if (recorded != hal::Status::kOk) return recorded;
  return onRecordedImu(rec);
}

template <typename S>
hal::Status Navigator<S>::onRecordedImu(const ImuRecord<S>& rec) {
  if (!isNewestRecord<S>(samples_, rec)) {
    ++diag_.imu_rejected;
    return hal::Status::kInvalidSample;
  }
  ++diag_.imu_samples;
  hal::Status st = hal::Status::kOk;
  if (live_started_) {
    // Integrate from the record, as every replay does: the double→S conversion happens once either way.
    st = live_.step(rec.toSample());
    if (st == hal::Status::kGap) ++diag_.imu_gaps;
    checkIntegrity();
  } else {
    output_.state.t_us = rec.t_meas_us;
  }
  updateOutput();
  return st == hal::Status::kPrimed ? hal::Status::kOk : st;
}

template <typename S>
FixAnchor<S> Navigator<S>::anchorOf(std::size_t i) const {
  const FixRecord<S>& r = fixes_.at(i);
  FixAnchor<S> a;
  a.t_us = r.fix.t_meas_us;
  a.p_n_m = r.state.p_n_m;
  a.q_nb = r.state.q_nb;
  a.has_attitude = r.fix.has_attitude;
  return a;
}

template <typename S>
FixOutcome Navigator<S>::onFix(const hal::AbsoluteFix& fix) {
  const FixOutcome o = submitFix(fix);
  if (o == FixOutcome::kApplied) work(UINT64_MAX);
  return o;
}

template <typename S>
FixOutcome Navigator<S>::submitFix(const hal::AbsoluteFix& fix) {
  if (config_.drift == DriftMode::kDevice && device_ == nullptr) return FixOutcome::kUnsupported;
  if (reset_after_us_ != hal::kTimeUnknownUs && fix.t_meas_us <= reset_after_us_) {
    ++diag_.integrity.fixes_before_reset;
    return FixOutcome::kTooOld;
  }
  std::size_t idx = 0;
  const FixOutcome admitted = admitFix<S>(samples_, fixes_, fix.t_meas_us, diag_, &idx);
  if (admitted != FixOutcome::kApplied) return admitted;
  // Records older than the history are kept only as the two predecessors a window may need.
  std::size_t first_in_history = 0;
  while (first_in_history < fixes_.size() && fixes_.at(first_in_history).fix.t_meas_us < samples_.oldestTimeUs()) {
    ++first_in_history;
  }
  std::size_t dropped = first_in_history > 2 ? first_in_history - 2 : 0;
  if (fixes_.size() - dropped == fixes_.capacity()) {
    if (idx == dropped) {
      ++diag_.fixes_too_old;
      return FixOutcome::kTooOld;
    }
    ++dropped;
    ++diag_.fixes_evicted;
  }
  fixes_.dropOldest(dropped);
  idx -= dropped;
  if (idx < fixes_.size()) ++diag_.fixes_out_of_order;
  fixes_.insertAt(idx, fix);
  ++diag_.fixes_applied;
  lost_ = false;

  if (job_.active) {
    ++diag_.jobs_restarted;
    const std::size_t next = job_.next_fix > dropped ? job_.next_fix - dropped : 0;
    job_.next_fix = job_.replaying ? idx : (idx < next ? idx : next);
    job_.first_fix = job_.first_fix > dropped ? job_.first_fix - dropped : 0;
    if (idx < job_.first_fix) job_.first_fix = idx;
    job_.replaying = false;
  } else {
    job_ = Job{};
    job_.active = true;
    job_.next_fix = idx;
    job_.first_fix = idx;
  }
  updateOutput();
  return FixOutcome::kApplied;
}

template <typename S>
std::uint64_t Navigator<S>::work(std::uint64_t max_steps) {
  if (!job_.active) return 0;
  ++job_.calls;
  std::uint64_t spent = 0;
  while (job_.active && spent < max_steps) {
    if (!job_.replaying) {
      if (job_.next_fix < fixes_.size()) {
        std::uint64_t steps = 0;
        deriveFix(job_.next_fix++, &steps);  // one derivation is not split
        spent += steps;
        continue;
      }
      // Derivations done: start the replay cursor at the newest fix, primed as SegmentRunner does.
      const FixRecord<S>& last = fixes_.at(fixes_.size() - 1);
      SegmentRunner<S> run(samples_, config_.strapdown);
      run.start(last.state, last.corrections);
      cursor_ = run.strapdown();
      job_.replaying = true;
      continue;
    }
    // Step the records after the cursor (found by time: the ring may have moved between calls).
    std::size_t i = samples_.upperBound(cursor_.state().t_us);
    while (i < samples_.size() && spent < max_steps) {
      cursor_.step(samples_.at(i++).toSample());
      ++spent;
    }
    if (i == samples_.size()) finishJob();
  }
  job_.steps += spent;
  diag_.replay_steps_total += spent;
  if (!job_.active) {  // finished in this call
    diag_.replay_steps_last = job_.steps;
    if (job_.steps > diag_.replay_steps_max) diag_.replay_steps_max = job_.steps;
  }
  return spent;
}

template <typename S>
void Navigator<S>::finishJob() {
  live_ = cursor_;
  live_started_ = true;
  job_.active = false;
  if (job_.calls > 1) ++diag_.jobs_split;
  const auto refixes = static_cast<std::uint32_t>(fixes_.size() - job_.first_fix);
  if (refixes > diag_.refixes_max) diag_.refixes_max = refixes;
  updateOutput();
  checkIntegrity();
}

template <typename S>
void Navigator<S>::checkIntegrity() {
  const IntegrityFault f = checkNavState<S>(live_.state(), config_.integrity);
  if (f != IntegrityFault::kNone) loseTrack(f);
}

template <typename S>
void Navigator<S>::loseTrack(IntegrityFault fault) {
  diag_.integrity.count(fault);
  reset_after_us_ = samples_.empty() ? live_.state().t_us : samples_.newestTimeUs();
  fixes_.dropOldest(fixes_.size());
  job_ = Job{};
  live_ = Strapdown<S>(config_.strapdown);
  cursor_ = live_;
  live_started_ = false;
  lost_ = true;
  output_ = NavOutput<S>{};
  output_.state.t_us = reset_after_us_;
  updateOutput();
}

template <typename S>
void Navigator<S>::deriveFix(std::size_t m, std::uint64_t* steps) {
  FixRecord<S>& r = fixes_.at(m);
  const hal::AbsoluteFix& f = r.fix;
  const Quat<S> q_fix(static_cast<S>(f.q_nb[0]), static_cast<S>(f.q_nb[1]), static_cast<S>(f.q_nb[2]),
                      static_cast<S>(f.q_nb[3]));
  r.flags = 0;
  r.condition = 0.0;
  ImuCorrections<S> c{};
  bool prev_attitude_known = false;
  if (m > 0) {
    c = fixes_.at(m - 1).corrections;
    prev_attitude_known = (fixes_.at(m - 1).flags & kFixAttitudeKnown) != 0;
  }
  // The previous fix's estimate propagated to this fix: only a position-only fix's attitude and a velocity
  // without a window in history need it, so it is integrated only then (a pass saved on most fixes).
  NavState<S> predicted{};
  bool have_predicted = false;
  const auto predict = [&]() -> const NavState<S>& {
    if (!have_predicted) {
      const FixRecord<S>& prev = fixes_.at(m - 1);
      SegmentRunner<S> run(samples_, config_.strapdown);
      run.start(prev.state, prev.corrections);
      run.advanceTo(f.t_meas_us);
      *steps += run.steps();
      predicted = run.state();
      have_predicted = true;
    }
    return predicted;
  };
  r.state.t_us = f.t_meas_us;
  r.state.p_n_m = toVec3<S>(f.p_n_m);
  // kDevice: learn the device-frame → ENU alignment at fixes with an attitude, carry it otherwise.
  Quat<S> q_dev_now;
  const bool have_dev = config_.drift == DriftMode::kDevice && interpolateAttitude<S>(*device_, f.t_meas_us, &q_dev_now);
  if (have_dev && f.has_attitude) {
    r.device_to_n = (q_fix * q_dev_now.conjugate()).normalized();
    r.flags |= kFixDeviceAligned;
  } else if (m > 0 && (fixes_.at(m - 1).flags & kFixDeviceAligned)) {
    r.device_to_n = fixes_.at(m - 1).device_to_n;
    r.flags |= kFixDeviceAligned;
  }
  if (!f.has_attitude && have_dev && (r.flags & kFixDeviceAligned)) {
    r.state.q_nb = (r.device_to_n * q_dev_now).normalized();  // the device's attitude, in ENU
    r.flags |= kFixAttitudeKnown;
  } else if (f.has_attitude) {
    r.state.q_nb = q_fix;
    r.flags |= kFixAttitudeKnown;
  } else if (m > 0) {
    r.state.q_nb = predict().q_nb;  // position-only fix: keep the propagated attitude
    if (prev_attitude_known) r.flags |= kFixAttitudeKnown;
  } else {
    r.state.q_nb = Quat<S>::Identity();
  }

  // Gyro drift over [m-1, m], solved exactly from the two attitudes: the fixes' own, or (kDevice) the
  // device's at the two fix times. Only the relative rotation matters, so the device's frame cancels.
  if (config_.drift == DriftMode::kOff) {
    c.gyro_drift_b_radps = Vec3<S>::Zero();
  } else if (config_.drift == DriftMode::kDevice && m > 0) {
    const FixRecord<S>& prev = fixes_.at(m - 1);
    Quat<S> qa;
    Quat<S> qb;
    if (interpolateAttitude<S>(*device_, prev.fix.t_meas_us, &qa) && interpolateAttitude<S>(*device_, f.t_meas_us, &qb)) {
      const DriftSolution<S> d = solveDrift<S>(samples_, config_.strapdown, prev.fix.t_meas_us, qa, f.t_meas_us, qb,
                                               prev.corrections.gyro_drift_b_radps, config_.drift_solver);
      *steps += d.steps;
      if (d.converged) {
        c.gyro_drift_b_radps = d.drift_b_radps;
        r.flags |= kFixDriftEstimated;
      } else {
        ++diag_.drift_not_converged;
      }
    } else {
      ++diag_.device_attitude_missing;
    }
  } else if (config_.drift == DriftMode::kFixes && m > 0 && f.has_attitude && fixes_.at(m - 1).fix.has_attitude) {
    const FixRecord<S>& prev = fixes_.at(m - 1);
    const DriftSolution<S> d = solveDrift<S>(samples_, config_.strapdown, prev.fix.t_meas_us, prev.state.q_nb,
                                             f.t_meas_us, q_fix, prev.corrections.gyro_drift_b_radps,
                                             config_.drift_solver);
    *steps += d.steps;
    if (d.converged) {
      c.gyro_drift_b_radps = d.drift_b_radps;
      r.flags |= kFixDriftEstimated;
    } else {
      ++diag_.drift_not_converged;  // keep the previous drift
    }
  }

  // Velocity (and bias) from this fix and the ones before it.
  const bool window3 = m >= 2 && config_.bias == BiasMode::kOn;
  const bool truncated = window3 && fixes_.at(m - 2).fix.t_meas_us < samples_.oldestTimeUs();
  if (truncated) {
    r.flags |= kFixWindowTruncated;
    ++diag_.windows_truncated;
  }
  if (window3 && !truncated) {
    const VelocityBiasSolution<S> vb = solveVelocityBias<S>(
        samples_, config_.strapdown, anchorOf(m - 2), anchorOf(m - 1), anchorOf(m),
        fixes_.at(m - 1).corrections.gyro_drift_b_radps, c.gyro_drift_b_radps, c.accel_bias_b_mps2,
        config_.max_condition);
    *steps += vb.steps;
    c.accel_bias_b_mps2 = vb.accel_bias_b_mps2;
    r.state.v_n_mps = vb.v_last_n_mps;
    r.condition = vb.condition;
    r.flags |= kFixVelocityKnown | kFixBiasEstimated;
    if (vb.ill_conditioned) {
      r.flags |= kFixIllConditioned;
      ++diag_.ill_conditioned;
    }
  } else if (m >= 1 && fixes_.at(m - 1).fix.t_meas_us >= samples_.oldestTimeUs()) {
    if (config_.bias == BiasMode::kOff) c.accel_bias_b_mps2 = Vec3<S>::Zero();
    const VelocityBiasSolution<S> v2 = solveVelocityTwoFixes<S>(samples_, config_.strapdown, anchorOf(m - 1),
                                                                anchorOf(m), c.gyro_drift_b_radps,
                                                                c.accel_bias_b_mps2);
    *steps += v2.steps;
    r.state.v_n_mps = v2.v_last_n_mps;
    r.flags |= kFixVelocityKnown;
  } else if (m >= 1) {
    r.state.v_n_mps = predict().v_n_mps;  // no window in history: keep the propagated velocity
    if (fixes_.at(m - 1).flags & kFixVelocityKnown) r.flags |= kFixVelocityKnown;
  } else {
    r.state.v_n_mps = Vec3<S>::Zero();
  }
  if (config_.bias == BiasMode::kOff) c.accel_bias_b_mps2 = Vec3<S>::Zero();
  r.corrections = c;
}

template <typename S>
void Navigator<S>::updateOutput() {
  if (!live_started_) {
    output_.status = lost_ ? NavStatus::kLost : NavStatus::kInitialising;
    output_.position_valid = false;
    output_.replay_pending = job_.active;
    return;
  }
  const FixRecord<S>& last = fixes_.at(fixes_.size() - 1);
  output_.state = live_.state();
  output_.corrections = last.corrections;
  output_.fix_age_us = output_.state.t_us - last.fix.t_meas_us;
  if ((last.flags & kFixVelocityKnown) == 0) {
    output_.status = NavStatus::kInitialising;
  } else if (output_.fix_age_us > config_.coast_after_us) {
    output_.status = NavStatus::kCoasting;
  } else {
    output_.status = NavStatus::kTracking;
  }
  output_.position_valid = output_.status != NavStatus::kInitialising;
  output_.replay_pending = job_.active;
}

template class Navigator<float>;
template class Navigator<double>;

}  // namespace irbnav::core
