// The sender clock's offset, from below (clock_offset_estimator.hpp).
#include "irbnav/drivers/fixlink/clock_offset_estimator.hpp"

namespace irbnav::drivers::fixlink {

void ClockOffsetEstimator::seed(hal::DurationUs bound, hal::TimeUs t_local_us) {
  offset_us_ = bound;
  seed_local_us_ = t_local_us;
  ref_pending_ = true;
  valid_ = true;
  candidates_ = 0;
}

hal::DurationUs ClockOffsetEstimator::observe(hal::TimeUs t_sender_us, hal::TimeUs t_local_us) {
  ++observations_;
  const hal::DurationUs bound = t_local_us - t_sender_us;
  if (!valid_) {
    seed(bound, t_local_us);
    last_local_us_ = t_local_us;
    return offset_us_;
  }
  const hal::DurationUs elapsed = t_local_us - last_local_us_;
  if (elapsed > 0) {
    // Rise by at most max_drift_ppm of the elapsed time (elapsed < 2^63 / 1e6 is not guaranteed: divide first).
    const hal::DurationUs whole_s = elapsed / 1'000'000;
    const hal::DurationUs rest = elapsed % 1'000'000;
    offset_us_ += whole_s * config_.max_drift_ppm + rest * config_.max_drift_ppm / 1'000'000;
    last_local_us_ = t_local_us;
  }
  if (bound <= offset_us_) {
    offset_us_ = bound;
    candidates_ = 0;
  } else if (bound - offset_us_ > config_.step_threshold_us) {
    candidate_min_us_ = candidates_ == 0 || bound < candidate_min_us_ ? bound : candidate_min_us_;
    if (++candidates_ >= config_.step_confirm) {
      seed(candidate_min_us_, t_local_us);
      ++steps_;
    }
  } else {
    candidates_ = 0;
  }
  // The skew's reference: the estimate 10 s after the seed, when a late first datagram no longer biases it.
  if (ref_pending_ && t_local_us - seed_local_us_ >= kSkewSettleUs) {
    ref_offset_us_ = offset_us_;
    ref_local_us_ = t_local_us;
    ref_pending_ = false;
  }
  return offset_us_;
}

double ClockOffsetEstimator::skewPpm() const {
  const hal::DurationUs span = last_local_us_ - ref_local_us_;
  if (!valid_ || ref_pending_ || span < kSkewSettleUs) return 0.0;
  return static_cast<double>(offset_us_ - ref_offset_us_) / static_cast<double>(span) * 1e6;
}

}  // namespace irbnav::drivers::fixlink
