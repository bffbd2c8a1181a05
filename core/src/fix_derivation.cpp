// A fix's derivation in parts (navigator.hpp): the attitude, drift, velocity and bias at a fix record, each
// pass through the navigator's runner within the work() budget. What needs no pass is decided and written
// when it begins; then the passes due run in this order: the previous fix's estimate propagated to this
// fix (only for what has no better source), the drift's iterations, the velocity window. The operations
// and their order are those of one unsplit derivation, so the record's bits do not depend on the budget.
#include "irbnav/core/navigator.hpp"

namespace irbnav::core {

template <typename S>
void Navigator<S>::beginDerivation(std::size_t m) {
  const hal::AbsoluteFix& f = fixes_.at(m).fix;
  const Quat<S> q_fix(static_cast<S>(f.q_nb[0]), static_cast<S>(f.q_nb[1]), static_cast<S>(f.q_nb[2]),
                      static_cast<S>(f.q_nb[3]));
  Derivation& d = derivation_;
  d = Derivation{};
  d.oldest_at_begin_us = samples_.oldestTimeUs();
  d.device_to_n = fixes_.at(m).device_to_n;  // kept unless learnt or carried (as before)
  bool prev_attitude_known = false;
  if (m > 0) {
    d.c = fixes_.at(m - 1).corrections;
    prev_attitude_known = (fixes_.at(m - 1).flags & kFixAttitudeKnown) != 0;
  }
  d.state.t_us = f.t_meas_us;
  d.state.p_n_m = toVec3<S>(f.p_n_m);
  // kDevice: learn the device-frame → ENU alignment at fixes with an attitude, carry it otherwise.
  Quat<S> q_dev_now;
  const bool have_dev = config_.drift == DriftMode::kDevice && interpolateAttitude<S>(*device_, f.t_meas_us, &q_dev_now);
  if (have_dev && f.has_attitude) {
    d.device_to_n = (q_fix * q_dev_now.conjugate()).normalized();
    d.flags |= kFixDeviceAligned;
  } else if (m > 0 && (fixes_.at(m - 1).flags & kFixDeviceAligned)) {
    d.device_to_n = fixes_.at(m - 1).device_to_n;
    d.flags |= kFixDeviceAligned;
  }
  // The previous fix's estimate propagated to this fix is needed only by a position-only fix's attitude
  // and by a velocity without a window in history (a pass saved on most fixes).
  bool predict = false;
  if (!f.has_attitude && have_dev && (d.flags & kFixDeviceAligned)) {
    d.state.q_nb = (d.device_to_n * q_dev_now).normalized();  // the device's attitude, in ENU
    d.flags |= kFixAttitudeKnown;
  } else if (f.has_attitude) {
    d.state.q_nb = q_fix;
    d.flags |= kFixAttitudeKnown;
  } else if (m > 0) {
    d.attitude_predicted = true;  // position-only fix: keep the propagated attitude
    predict = true;
    if (prev_attitude_known) d.flags |= kFixAttitudeKnown;
  } else {
    d.state.q_nb = Quat<S>::Identity();
  }

  // Gyro drift over [m-1, m], solved exactly from the two attitudes: the fixes' own, or (kDevice) the
  // device's at the two fix times. Only the relative rotation matters, so the device's frame cancels.
  if (config_.drift == DriftMode::kOff) {
    d.c.gyro_drift_b_radps = Vec3<S>::Zero();
  } else if (config_.drift == DriftMode::kDevice && m > 0) {
    const FixRecord<S>& prev = fixes_.at(m - 1);
    Quat<S> qa;
    Quat<S> qb;
    if (interpolateAttitude<S>(*device_, prev.fix.t_meas_us, &qa) && interpolateAttitude<S>(*device_, f.t_meas_us, &qb)) {
      drift_.begin(prev.fix.t_meas_us, qa, f.t_meas_us, qb, prev.corrections.gyro_drift_b_radps, config_.drift_solver);
      d.drift_solved = true;
    } else {
      ++diag_.device_attitude_missing;
    }
  } else if (config_.drift == DriftMode::kFixes && m > 0 && f.has_attitude && fixes_.at(m - 1).fix.has_attitude) {
    const FixRecord<S>& prev = fixes_.at(m - 1);
    drift_.begin(prev.fix.t_meas_us, prev.state.q_nb, f.t_meas_us, q_fix, prev.corrections.gyro_drift_b_radps,
                 config_.drift_solver);
    d.drift_solved = true;
  }

  // Velocity (and bias) from this fix and the ones before it.
  const bool window3 = m >= 2 && config_.bias == BiasMode::kOn;
  const bool truncated = window3 && fixes_.at(m - 2).fix.t_meas_us < samples_.oldestTimeUs();
  if (truncated) {
    d.flags |= kFixWindowTruncated;
    ++diag_.windows_truncated;
  }
  d.t_first_us = f.t_meas_us;
  if (window3 && !truncated) {
    d.velocity = VelocityFrom::kThreeFixes;
    d.t_first_us = fixes_.at(m - 2).fix.t_meas_us;
  } else if (m >= 1 && fixes_.at(m - 1).fix.t_meas_us >= samples_.oldestTimeUs()) {
    d.velocity = VelocityFrom::kTwoFixes;
    d.t_first_us = fixes_.at(m - 1).fix.t_meas_us;
  } else if (m >= 1) {
    d.velocity = VelocityFrom::kPrediction;  // no window in history: keep the propagated velocity
    predict = true;
    if (fixes_.at(m - 1).flags & kFixVelocityKnown) d.flags |= kFixVelocityKnown;
  } else {
    d.state.v_n_mps = Vec3<S>::Zero();
  }
  if (d.drift_solved && drift_.startUs() < d.t_first_us) d.t_first_us = drift_.startUs();
  d.phase = predict ? Phase::kPredict : (d.drift_solved ? Phase::kDrift : Phase::kVelocity);
}

template <typename S>
FixAnchor<S> Navigator<S>::anchorOfDerivation(const hal::AbsoluteFix& f) const {
  FixAnchor<S> a;
  a.t_us = f.t_meas_us;
  a.p_n_m = derivation_.state.p_n_m;
  a.q_nb = derivation_.state.q_nb;
  a.has_attitude = f.has_attitude;
  return a;
}

template <typename S>
bool Navigator<S>::derivationLostItsSamples() const {
  // A pass would start before the oldest sample, which was there when the derivation began.
  const Derivation& d = derivation_;
  return d.t_first_us >= d.oldest_at_begin_us && d.t_first_us < samples_.oldestTimeUs();
}

template <typename S>
bool Navigator<S>::continueDerivation(std::size_t m, std::uint64_t max_steps, std::uint64_t* spent) {
  FixRecord<S>& r = fixes_.at(m);
  Derivation& d = derivation_;
  std::uint64_t used = 0;
  while (d.phase != Phase::kDone) {
    const std::uint64_t left = max_steps - used;
    if (d.phase == Phase::kPredict) {
      if (!d.pass_begun) {
        const FixRecord<S>& prev = fixes_.at(m - 1);
        run_.setOutputs(StrapdownOutputs::kFull);
        run_.start(prev.state, prev.corrections);
        d.pass_begun = true;
      }
      const std::uint64_t before = run_.steps();
      const auto progress = run_.advanceBy(r.fix.t_meas_us, left, [](const NavState<S>&, std::size_t) {});
      used += run_.steps() - before;
      if (progress == SegmentRunner<S>::Progress::kMore) break;
      if (d.attitude_predicted) d.state.q_nb = run_.state().q_nb;
      if (d.velocity == VelocityFrom::kPrediction) d.state.v_n_mps = run_.state().v_n_mps;
      d.phase = d.drift_solved ? Phase::kDrift : Phase::kVelocity;
      d.pass_begun = false;
    } else if (d.phase == Phase::kDrift) {
      if (!drift_.work(run_, left, &used)) break;
      const DriftSolution<S>& ds = drift_.solution();
      if (ds.converged) {
        d.c.gyro_drift_b_radps = ds.drift_b_radps;
        d.flags |= kFixDriftEstimated;
      } else {
        ++diag_.drift_not_converged;  // keep the previous drift
      }
      d.phase = Phase::kVelocity;
    } else {
      const bool three = d.velocity == VelocityFrom::kThreeFixes;
      if (three || d.velocity == VelocityFrom::kTwoFixes) {
        if (!d.pass_begun) {
          if (three) {
            velocity_.beginThree(anchorOf(m - 2), anchorOf(m - 1), anchorOfDerivation(r.fix),
                                 fixes_.at(m - 1).corrections.gyro_drift_b_radps, d.c.gyro_drift_b_radps,
                                 d.c.accel_bias_b_mps2, config_.max_condition);
          } else {
            if (config_.bias == BiasMode::kOff) d.c.accel_bias_b_mps2 = Vec3<S>::Zero();
            velocity_.beginTwo(anchorOf(m - 1), anchorOfDerivation(r.fix), d.c.gyro_drift_b_radps, d.c.accel_bias_b_mps2);
          }
          d.pass_begun = true;
        }
        if (!velocity_.work(run_, left, &used)) break;
        const VelocityBiasSolution<S>& vb = velocity_.solution();
        d.state.v_n_mps = vb.v_last_n_mps;
        d.flags |= kFixVelocityKnown;
        if (three) {
          d.c.accel_bias_b_mps2 = vb.accel_bias_b_mps2;
          d.condition = vb.condition;
          d.flags |= kFixBiasEstimated;
          if (vb.ill_conditioned) {
            d.flags |= kFixIllConditioned;
            ++diag_.ill_conditioned;
          }
        }
      }
      if (config_.bias == BiasMode::kOff) d.c.accel_bias_b_mps2 = Vec3<S>::Zero();
      // Written whole at the end: until then the record keeps what it held (the output and any reader of
      // the history never see a fix half derived).
      r.state = d.state;
      r.corrections = d.c;
      r.flags = d.flags;
      r.condition = d.condition;
      r.device_to_n = d.device_to_n;
      d.phase = Phase::kDone;
    }
  }
  *spent += used;
  return d.phase == Phase::kDone;
}

#define IRBNAV_INSTANTIATE(S)                                                                 \
  template void Navigator<S>::beginDerivation(std::size_t);                                   \
  template bool Navigator<S>::derivationLostItsSamples() const;                               \
  template FixAnchor<S> Navigator<S>::anchorOfDerivation(const hal::AbsoluteFix&) const;      \
  template bool Navigator<S>::continueDerivation(std::size_t, std::uint64_t, std::uint64_t*);
IRBNAV_INSTANTIATE(float)
IRBNAV_INSTANTIATE(double)
#undef IRBNAV_INSTANTIATE

}  // namespace irbnav::core
