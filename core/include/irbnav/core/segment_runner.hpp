#pragma once
/// @file
/// SegmentRunner: integrates the recorded IMU history over [t_start, t_end], exactly as the live path
/// does (the same Strapdown, the same records, the same order of operations). Every estimate and every
/// replay of the navigator goes through it, which is what makes a late fix's result bit-identical to an
/// on-time one (docs/navigator.md, "Why replays are exact").
///
/// start() primes the strapdown with the last record at or before the start time (so the first interval
/// interpolates exactly as a live reset between two samples would), advanceTo() steps every record up to
/// t_end and then stops exactly at t_end by interpolation; advanceBy() does the same in parts, across calls
/// between which the history takes new records. Holds a reference to the history.
/// Never allocates.

#include <cstddef>
#include <cstdint>

#include "irbnav/core/nav_state.hpp"
#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/strapdown.hpp"
#include "irbnav/hal/plausibility.hpp"

namespace irbnav::core {

/// The core's own plausibility check of every sample it records: the widest range of any sensor irbnav reads,
/// with the usual margin (hal/plausibility.hpp). The input doors check their own sensor's range first and count
/// by reason; this is the last line of defence for a caller that feeds the core directly.
inline constexpr hal::ImuLimits kCoreImuLimits = hal::withMargin(hal::kAnyImuRange, hal::kDefaultRangeMargin);

/// The recording side of the same records, shared by both navigators' onImu() and by a history shared
/// between navigators (shared_sample_feed.hpp): a plausible sample (hal::checkImuSample against
/// kCoreImuLimits) after the newest recorded one is pushed and returned in `rec` (kOk; the navigator that
/// propagates it counts it); otherwise kInvalidSample (also counted in diag.imu_implausible) or
/// kTimeNotIncreasing, counted in diag.imu_rejected, and nothing is recorded.
template <typename S, typename Diagnostics>
hal::Status recordImuSample(SampleHistoryBase<S>& history, const hal::ImuSample& sample, Diagnostics& diag,
                            ImuRecord<S>& rec) {
  hal::Status st = hal::Status::kOk;
  if (hal::checkImuSample(sample, kCoreImuLimits) != hal::ImuCheck::kPlausible) {
    st = hal::Status::kInvalidSample;
    ++diag.imu_implausible;
  } else if (!history.empty() && sample.t_meas_us <= history.newestTimeUs()) {
    st = hal::Status::kTimeNotIncreasing;
  }
  if (st != hal::Status::kOk) {
    ++diag.imu_rejected;
    return st;
  }
  rec = ImuRecord<S>::fromSample(sample);
  history.push(rec);
  return st;
}

/// The check of onRecordedImu(): `rec` must be the newest record of the navigator's own history, i.e. the
/// navigator and the feed that recorded it share one history (anything else is a wiring error).
template <typename S>
bool isNewestRecord(const SampleHistoryBase<S>& history, const ImuRecord<S>& rec) {
  return !history.empty() && history.newestTimeUs() == rec.t_meas_us;
}

template <typename S>
class SegmentRunner {
 public:
  SegmentRunner(const SampleHistoryBase<S>& history, const StrapdownConfig& config)
      : history_(history), sd_(config) {}

  /// What each step computes (Strapdown::setOutputs); kept across start().
  void setOutputs(StrapdownOutputs outputs) { sd_.setOutputs(outputs); }

  /// Starts at `state` (valid at state.t_us) with the given corrections; the bias sensitivity restarts at 0.
  void start(const NavState<S>& state, const ImuCorrections<S>& corrections) {
    next_ = history_.upperBound(state.t_us);
    sd_.forgetSamples();
    sd_.clearBiasSensitivity();
    if (next_ > 0) {
      const ImuRecord<S>& prev = history_.at(next_ - 1);
      NavState<S> prime;
      prime.t_us = prev.t_meas_us;
      sd_.reset(prime);
      sd_.step(prev.toSample());  // same time as the state: only remembered (kPrimed)
    }
    sd_.reset(state);
    sd_.setCorrections(corrections);
  }

  /// Steps every record with t ≤ t_end, then interpolates to t_end. `on_step(state, record_index)` is
  /// called after each record's step. False if the history does not reach t_end (nothing is lost: the
  /// state is then at the newest record).
  template <typename OnStep>
  bool advanceTo(hal::TimeUs t_end_us, OnStep&& on_step) {
    return advanceBy(t_end_us, UINT64_MAX, on_step) != Progress::kShort;
  }
  bool advanceTo(hal::TimeUs t_end_us) {
    return advanceTo(t_end_us, [](const NavState<S>&, std::size_t) {});
  }

  /// advanceTo() in parts of at most `max_steps` strapdown steps (the interpolation to t_end is one): kMore
  /// when the budget ran out first, kReached at t_end, kShort when the history ends before it. Between
  /// parts the history may take new records (and drop its oldest): each part finds its next record again
  /// by time, so the steps are those of one advanceTo(), in the same order (the same bits). The record the
  /// pass started from must stay in the history: the caller checks (oldestTimeUs()) before it restarts.
  enum class Progress : std::uint8_t { kMore, kReached, kShort };
  template <typename OnStep>
  Progress advanceBy(hal::TimeUs t_end_us, std::uint64_t max_steps, OnStep&& on_step) {
    next_ = history_.upperBound(sd_.state().t_us);  // the state's time is the last record stepped
    std::uint64_t n = 0;
    while (next_ < history_.size() && history_.at(next_).t_meas_us <= t_end_us) {
      if (n == max_steps) return Progress::kMore;
      count(sd_.step(history_.at(next_).toSample()));
      on_step(sd_.state(), next_);
      ++next_;
      ++n;
    }
    if (sd_.state().t_us >= t_end_us) return Progress::kReached;
    if (next_ >= history_.size()) return Progress::kShort;
    if (n == max_steps) return Progress::kMore;
    count(sd_.stepTo(history_.at(next_).toSample(), t_end_us));
    return Progress::kReached;
  }

  /// Replaces the state at the current time (an attitude or position reset), keeping the sample memory.
  void resetState(const NavState<S>& state) { sd_.reset(state); }
  void setCorrections(const ImuCorrections<S>& c) { sd_.setCorrections(c); }
  const NavState<S>& state() const { return sd_.state(); }
  const Strapdown<S>& strapdown() const { return sd_; }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t gaps() const { return gaps_; }

 private:
  void count(hal::Status st) {
    if (st == hal::Status::kOk) ++steps_;
    if (st == hal::Status::kGap) ++gaps_;
  }

  const SampleHistoryBase<S>& history_;
  Strapdown<S> sd_;
  std::size_t next_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t gaps_ = 0;
};

}  // namespace irbnav::core
