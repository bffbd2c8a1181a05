// The filter's rewind and replay (filter_navigator.hpp; docs/eskf.md explains checkpoints and cost).
#include "irbnav/core/filter_navigator.hpp"

#include <cmath>

#include "irbnav/core/segment_runner.hpp"

namespace irbnav::core {

template <typename S>
FilterNavigator<S>::FilterNavigator(const FilterNavigatorConfig& config, SampleHistoryBase<S>& samples,
                                    FixHistoryBase<S>& fixes, CheckpointHistoryBase<S>& checkpoints)
    : config_(config), samples_(samples), fixes_(fixes), checkpoints_(checkpoints) {
  live_.filter = ErrorStateFilter<S>(config.filter);
  cursor_.filter = live_.filter;
}

template <typename S>
hal::Status FilterNavigator<S>::onImu(const hal::ImuSample& sample) {
  ImuRecord<S> rec;
  const hal::Status recorded = recordImuSample<S>(samples_, sample, diag_, rec);
  if (recorded != hal::Status::kOk) return recorded;
  return onRecordedImu(rec);
}

template <typename S>
hal::Status FilterNavigator<S>::onRecordedImu(const ImuRecord<S>& rec) {
  if (!isNewestRecord<S>(samples_, rec)) {
    ++diag_.imu_rejected;
    return hal::Status::kInvalidSample;
  }
  ++diag_.imu_samples;
  hal::Status st = hal::Status::kOk;
  if (live_.filter.initialised()) {
    st = live_.filter.predict(rec.toSample());  // from the record, as every replay does
    if (st == hal::Status::kGap) ++diag_.imu_gaps;
    const IntegrityFault fault = live_.filter.integrity(config_.integrity);
    if (fault != IntegrityFault::kNone) {
      loseTrack(fault);
      return st == hal::Status::kPrimed ? hal::Status::kOk : st;
    }
    // Only the filter that has every fix fused writes checkpoints: not the live one while a job runs.
    if (!job_.active) {
      const hal::TimeUs t = live_.filter.state().t_us;
      if (checkpoints_.empty() || t - checkpoints_.newestTimeUs() >= config_.checkpoint_interval_us) {
        checkpoint(live_);
      }
    }
  }
  updateOutput();
  return st == hal::Status::kPrimed ? hal::Status::kOk : st;
}

template <typename S>
FixOutcome FilterNavigator<S>::onFix(const hal::AbsoluteFix& fix) {
  const FixOutcome o = submitFix(fix);
  if (o == FixOutcome::kApplied) work(UINT64_MAX);
  return o;
}

template <typename S>
FixOutcome FilterNavigator<S>::submitFix(const hal::AbsoluteFix& fix) {
  if (reset_after_us_ != hal::kTimeUnknownUs && fix.t_meas_us <= reset_after_us_) {
    ++diag_.integrity.fixes_before_reset;
    return FixOutcome::kTooOld;
  }
  std::size_t idx = 0;
  const FixOutcome admitted = admitFix<S>(samples_, fixes_, fix.t_meas_us, diag_, &idx);
  if (admitted != FixOutcome::kApplied) return admitted;
  if (fixes_.size() == fixes_.capacity()) {
    if (idx == 0) {
      ++diag_.fixes_too_old;
      return FixOutcome::kTooOld;
    }
    fixes_.dropOldest(1);  // the oldest's verdict leaves the counters with it
    --idx;
    ++diag_.fixes_evicted;
  }
  if (idx < fixes_.size()) ++diag_.fixes_out_of_order;
  fixes_.insertAt(idx, fix);
  ++diag_.fixes_applied;
  lost_ = false;
  if (!job_.active) {
    startJob(fix.t_meas_us);
  } else if (fix.t_meas_us <= cursor_.filter.state().t_us) {
    ++diag_.jobs_restarted;  // the cursor is past it: rewind again
    startJob(fix.t_meas_us);
  }  // else the running replay meets it at its time
  updateOutput();
  return FixOutcome::kApplied;
}

template <typename S>
void FilterNavigator<S>::startJob(hal::TimeUs t_fix_us) {
  const bool was_active = job_.active;
  job_.active = true;
  if (!was_active) job_ = Job{true, 0, 0, 0};
  // The newest checkpoint strictly before the fix, if the history still reaches it.
  const std::size_t n = checkpoints_.upperBound(t_fix_us - 1);
  if (n > 0 && checkpoints_.at(n - 1).t_meas_us >= samples_.oldestTimeUs()) {
    const FilterCheckpoint<S>& c = checkpoints_.at(n - 1);
    cursor_.filter.restore(c.filter);
    cursor_.last_fix_us = c.last_fix_us;
    cursor_.started_us = c.started_us;
    cursor_.fixes_fused = c.fixes_fused;
    checkpoints_.dropFrom(t_fix_us);
    return;
  }
  // None: start over at the first fix the history covers.
  if (live_.filter.initialised() && t_fix_us > live_.started_us) ++diag_.filter_restarts;
  checkpoints_.clear();
  cursor_.filter.clear();  // in place: a whole filter is too large a temporary for the firmware's stack
  cursor_.last_fix_us = hal::kTimeUnknownUs;
  cursor_.started_us = hal::kTimeUnknownUs;
  cursor_.fixes_fused = 0;
  const std::size_t first = firstFixAfter(samples_.oldestTimeUs() - 1);
  if (first >= fixes_.size()) return;  // cannot happen: the fix just inserted is covered
  const hal::TimeUs t0 = fixes_.at(first).fix.t_meas_us;
  const std::size_t before = samples_.upperBound(t0 - 1);  // samples strictly before t0
  if (before > 0) {
    cursor_.filter.primeSample(samples_.at(before - 1).toSample());
  } else {
    cursor_.filter.primeSample(samples_.at(0).toSample());  // t0 is the oldest sample's time
    fuse(cursor_, first);
    checkpoint(cursor_);
  }
}

template <typename S>
std::size_t FilterNavigator<S>::firstFixAfter(hal::TimeUs t_us) const {
  std::size_t lo = 0;
  std::size_t hi = fixes_.size();
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (fixes_.at(mid).fix.t_meas_us <= t_us) lo = mid + 1; else hi = mid;
  }
  return lo;
}

template <typename S>
void FilterNavigator<S>::fuse(Track& track, std::size_t i) {
  FixRecord<S>& r = fixes_.at(i);
  const hal::AbsoluteFix& f = r.fix;
  if (r.flags & kFilterFixFused) {  // take the previous verdict back
    if (r.flags & kFilterFixPositionGated) --diag_.position_gated;
    if (r.flags & kFilterFixAttitudeGated) --diag_.attitude_gated;
    if (r.flags & kFilterFixWaiting) --diag_.fixes_waiting;
    if (r.flags & kFilterFixForced) --diag_.forced;
  }
  std::uint8_t flags = kFilterFixFused;
  if (!track.filter.initialised()) {
    if (track.filter.initialise(f) == hal::Status::kOk) {
      flags |= kFilterFixStartedFilter;
      track.last_fix_us = f.t_meas_us;
      track.started_us = f.t_meas_us;
      track.fixes_fused = 1;
    } else {
      flags |= kFilterFixWaiting;
      ++diag_.fixes_waiting;
    }
  } else {
    bool fused = false;
    const Vec3<S> p_fix = toVec3<S>(f.p_n_m);
    const Vec3<S> p_ref = track.filter.referencePositionN();
    if (job_fault_ == IntegrityFault::kNone && p_fix.allFinite() && p_ref.allFinite() &&
        static_cast<double>((p_fix - p_ref).norm()) > config_.integrity.max_innovation_m) {
      job_fault_ = IntegrityFault::kInnovationBeyondLimit;
    }
    const UpdateResult pos = track.filter.updatePosition(p_fix, f.sigma_pos_m);
    if (pos.outcome == UpdateOutcome::kGated) {
      flags |= kFilterFixPositionGated;
      ++diag_.position_gated;
    }
    if (pos.outcome == UpdateOutcome::kForced) flags |= kFilterFixForced;
    fused = pos.outcome == UpdateOutcome::kApplied || pos.outcome == UpdateOutcome::kForced;
    if (f.has_attitude) {
      const Quat<S> q(static_cast<S>(f.q_nb[0]), static_cast<S>(f.q_nb[1]), static_cast<S>(f.q_nb[2]),
                      static_cast<S>(f.q_nb[3]));
      const UpdateResult att = track.filter.updateAttitude(q, f.sigma_att_rad);
      if (att.outcome == UpdateOutcome::kGated) {
        flags |= kFilterFixAttitudeGated;
        ++diag_.attitude_gated;
      }
      if (att.outcome == UpdateOutcome::kForced) flags |= kFilterFixForced;
      fused = fused || att.outcome == UpdateOutcome::kApplied || att.outcome == UpdateOutcome::kForced;
    }
    if (fused) {
      track.last_fix_us = f.t_meas_us;
      ++track.fixes_fused;
    }
  }
  if (flags & kFilterFixForced) ++diag_.forced;
  r.flags = flags;
  r.state = track.filter.state();
  r.corrections = track.filter.corrections();
  ++job_.refixes;
}

template <typename S>
void FilterNavigator<S>::checkpoint(const Track& track) {
  if (!track.filter.initialised()) return;
  const hal::TimeUs t = track.filter.state().t_us;
  if (!checkpoints_.empty() && t <= checkpoints_.newestTimeUs()) return;
  FilterCheckpoint<S>& c = checkpoints_.pushSlot();  // written in place: no checkpoint on the stack
  c.t_meas_us = t;
  track.filter.save(c.filter);
  c.last_fix_us = track.last_fix_us;
  c.started_us = track.started_us;
  c.fixes_fused = track.fixes_fused;
  ++diag_.checkpoints_written;
}

template <typename S>
std::uint64_t FilterNavigator<S>::work(std::uint64_t max_steps) {
  if (!job_.active) return 0;
  ++job_.calls;
  std::uint64_t spent = 0;
  std::uint64_t spent_reported = 0;
  std::size_t i = samples_.upperBound(cursor_.filter.state().t_us);
  while (job_.active && spent < max_steps) {
    if (i >= samples_.size()) {
      job_.steps += spent;  // finishJob() reports the whole job
      diag_.replay_steps_total += spent;
      spent_reported = spent;
      finishJob();
      break;
    }
    const hal::ImuSample s = samples_.at(i).toSample();
    const hal::TimeUs t_now = cursor_.filter.state().t_us;
    const std::size_t f = firstFixAfter(t_now);
    const bool due = f < fixes_.size() && fixes_.at(f).fix.t_meas_us <= s.t_meas_us;
    if (due && fixes_.at(f).fix.t_meas_us < s.t_meas_us) {
      cursor_.filter.predictTo(s, fixes_.at(f).fix.t_meas_us);  // stop at the capture time; s stays ahead
      ++spent;
      fuse(cursor_, f);
      checkpoint(cursor_);
      continue;
    }
    cursor_.filter.predict(s);
    ++spent;
    ++i;
    if (due) {
      fuse(cursor_, f);
      checkpoint(cursor_);
    } else if (checkpoints_.empty() ||
               cursor_.filter.state().t_us - checkpoints_.newestTimeUs() >= config_.checkpoint_interval_us) {
      checkpoint(cursor_);
    }
  }
  job_.steps += spent - spent_reported;
  diag_.replay_steps_total += spent - spent_reported;
  return spent;
}

template <typename S>
void FilterNavigator<S>::finishJob() {
  live_ = cursor_;
  job_.active = false;
  if (job_.calls > 1) ++diag_.jobs_split;
  diag_.replay_steps_last = job_.steps;
  if (job_.steps > diag_.replay_steps_max) diag_.replay_steps_max = job_.steps;
  if (job_.refixes > diag_.refixes_max) diag_.refixes_max = job_.refixes;
  const IntegrityFault fault =
      job_fault_ != IntegrityFault::kNone ? job_fault_ : live_.filter.integrity(config_.integrity);
  job_fault_ = IntegrityFault::kNone;
  if (fault != IntegrityFault::kNone) {
    loseTrack(fault);
    return;
  }
  updateOutput();
}

template <typename S>
void FilterNavigator<S>::loseTrack(IntegrityFault fault) {
  diag_.integrity.count(fault);
  reset_after_us_ = samples_.empty() ? live_.filter.state().t_us : samples_.newestTimeUs();
  fixes_.dropOldest(fixes_.size());
  checkpoints_.clear();
  live_.filter.clear();  // in place: a whole filter is too large a temporary for the firmware's stack
  live_.last_fix_us = live_.started_us = hal::kTimeUnknownUs;
  live_.fixes_fused = 0;
  cursor_.filter.clear();
  cursor_.last_fix_us = cursor_.started_us = hal::kTimeUnknownUs;
  cursor_.fixes_fused = 0;
  job_ = Job{};
  job_fault_ = IntegrityFault::kNone;
  lost_ = true;
  output_ = NavOutput<S>{};  // nothing of the diverged state is kept, even in the cells not published
  output_.state.t_us = reset_after_us_;
  updateOutput();
}

template <typename S>
void FilterNavigator<S>::updateOutput() {
  output_.replay_pending = job_.active;
  if (!live_.filter.initialised()) {
    output_.status = lost_ ? NavStatus::kLost : NavStatus::kInitialising;
    output_.position_valid = false;
    output_.fix_age_us = -1;
    output_.r95_m = S(-1);
    return;
  }
  output_.state = live_.filter.state();
  output_.state.p_n_m = live_.filter.referencePositionN();  // the fixes' point (FilterConfig's lever arm)
  output_.corrections = live_.filter.corrections();
  output_.fix_age_us = output_.state.t_us - live_.last_fix_us;
  if (live_.fixes_fused < 2) {
    output_.status = NavStatus::kInitialising;  // one fix: the velocity is still the prior's
  } else if (output_.fix_age_us > config_.coast_after_us) {
    output_.status = NavStatus::kCoasting;
  } else {
    output_.status = NavStatus::kTracking;
  }
  output_.position_valid = output_.status != NavStatus::kInitialising;
  output_.r95_m = output_.position_valid ? live_.filter.horizontalRadius95M() : S(-1);
}

template class FilterNavigator<float>;
template class FilterNavigator<double>;

}  // namespace irbnav::core
