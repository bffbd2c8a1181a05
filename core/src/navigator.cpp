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
      run_(samples, config.strapdown) {}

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
    // A derivation under way reads its fix and the two before it: it goes on if they all stay and the new
    // fix comes after it (it changes nothing the derivation reads); otherwise it begins again.
    const std::size_t reads_from = job_.next_fix - (job_.next_fix < 2 ? job_.next_fix : 2);
    job_.deriving = job_.deriving && !job_.replaying && reads_from >= dropped && idx > next;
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
        if (!job_.deriving || derivationLostItsSamples()) {
          beginDerivation(job_.next_fix);
          job_.deriving = true;
        }
        if (continueDerivation(job_.next_fix, max_steps - spent, &spent)) {
          job_.deriving = false;
          ++job_.next_fix;
        }
        continue;
      }
      // Derivations done: the replay starts at the newest fix, primed as every pass is.
      const FixRecord<S>& last = fixes_.at(fixes_.size() - 1);
      run_.setOutputs(StrapdownOutputs::kFull);
      run_.start(last.state, last.corrections);
      job_.replaying = true;
      continue;
    }
    // Step the records after the cursor (found by time: the ring may have moved between calls).
    const std::uint64_t before = run_.steps() + run_.gaps();  // every record stepped counts
    const auto progress =
        run_.advanceBy(samples_.newestTimeUs(), max_steps - spent, [](const NavState<S>&, std::size_t) {});
    spent += run_.steps() + run_.gaps() - before;
    if (progress != SegmentRunner<S>::Progress::kMore) finishJob();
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
  live_ = run_.strapdown();
  live_started_ = true;
  const FixRecord<S>& last = fixes_.at(fixes_.size() - 1);
  live_fix_t_us_ = last.fix.t_meas_us;
  live_fix_flags_ = last.flags;
  live_corrections_ = last.corrections;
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
  live_started_ = false;
  lost_ = true;
  output_ = NavOutput<S>{};
  output_.state.t_us = reset_after_us_;
  updateOutput();
}

template <typename S>
void Navigator<S>::updateOutput() {
  if (!live_started_) {
    output_.status = lost_ ? NavStatus::kLost : NavStatus::kInitialising;
    output_.position_valid = false;
    output_.replay_pending = job_.active;
    return;
  }
  output_.state = live_.state();
  output_.corrections = live_corrections_;
  output_.fix_age_us = output_.state.t_us - live_fix_t_us_;
  if ((live_fix_flags_ & kFixVelocityKnown) == 0) {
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
