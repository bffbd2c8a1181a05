#pragma once
/// @file
/// ClockOffsetEstimator: maps a fix sender's clock (the phone's or the cloud client's) onto the rig's local
/// clock (docs/live.md, "Clock domains").
///
/// Each authenticated datagram carries the sender's send time s; it arrives at local time r. The network
/// delay d = r − (s + offset) is never negative, so every datagram gives an upper bound r − s on the offset
/// (local = sender + offset). The estimate is the lower envelope of those bounds: it follows a falling
/// bound at once, and rises by at most max_drift_ppm of the elapsed local time, so a sender clock that
/// runs slower than the local one (a rising offset) is followed while a single late datagram (a large
/// bound) moves nothing: the method of DeviceTimeMapper (drivers/gx3) and libbot's timestamp_sync.
/// A clock step (the sender's clock set back, e.g. by NTP) shows as bounds far above the estimate:
/// step_confirm of them in a row, each over step_threshold_us above, re-seed the estimate at their
/// smallest, and the step is counted. The skew (the clocks' rate difference) is the slope of the
/// estimate from 10 s after the last seed, for the status line.
/// Accuracy: the estimate sits at about the smallest delay of the last few datagrams plus the allowance's
/// rise since (500 ppm: 0.5 ms a second). At one datagram a second through a network of 0.3 ms + 2 ms mean
/// exponential delay with 5 % held up to 0.4 s, it is 1.0-1.6 ms off on average and 5 ms at worst over an
/// hour, for sender clocks an hour off drifting ±300 ppm (clock_offset_estimator_test.cpp): 8 mm of
/// walking at 1.5 m/s.
/// Time: int64 µs; inputs must satisfy |t| < 2^62 (fix_ingest.hpp checks that first), so no sum overflows.
/// Never allocates, never throws, never reads a clock.

#include <cstdint>

#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::fixlink {

struct ClockOffsetConfig {
  std::int64_t max_drift_ppm = 500;              ///< Fastest rise followed (crystals: ±50 ppm; margin).
  hal::DurationUs step_threshold_us = 250'000;  ///< A bound this far above the estimate is a step candidate.
  int step_confirm = 3;                          ///< Candidates in a row that make a step.
};

class ClockOffsetEstimator {
 public:
  explicit ClockOffsetEstimator(const ClockOffsetConfig& config = ClockOffsetConfig{}) : config_(config) {}

  /// One observation: sent at t_sender_us (sender's clock), arrived at t_local_us. Returns the estimate.
  hal::DurationUs observe(hal::TimeUs t_sender_us, hal::TimeUs t_local_us);

  bool valid() const { return valid_; }
  /// local = sender + offset(), as of the last observation (0 before the first).
  hal::DurationUs offset() const { return offset_us_; }
  /// Sender time → local time.
  hal::TimeUs toLocal(hal::TimeUs t_sender_us) const { return t_sender_us + offset_us_; }
  /// The offset's slope from 10 s after the last seed, ppm (0 until 10 s more have passed).
  double skewPpm() const;
  std::uint64_t observations() const { return observations_; }
  std::uint64_t steps() const { return steps_; }

 private:
  void seed(hal::DurationUs bound, hal::TimeUs t_local_us);

  ClockOffsetConfig config_;
  bool valid_ = false;
  hal::DurationUs offset_us_ = 0;
  hal::TimeUs last_local_us_ = 0;
  static constexpr hal::DurationUs kSkewSettleUs = 10 * hal::kUsPerS;
  hal::TimeUs seed_local_us_ = 0;
  bool ref_pending_ = true;
  hal::DurationUs ref_offset_us_ = 0;
  hal::TimeUs ref_local_us_ = 0;
  int candidates_ = 0;
  hal::DurationUs candidate_min_us_ = 0;
  std::uint64_t observations_ = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace irbnav::drivers::fixlink
