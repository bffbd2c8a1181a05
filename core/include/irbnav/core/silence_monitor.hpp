#pragma once
/// @file
/// SilenceMonitor: the silences of a sample stream (an unplugged device, a cut cable, a stalled port): a
/// silence begins when no sample has arrived for longer than the threshold since the last one, and ends, the
/// stream recovered, at the next sample. Time base: the samples' arrival times (t_rx_us) and the caller's
/// clock, the same one, in µs; the monitor never reads a clock. Before the first sample nothing is silent (a
/// device that has not started is not an unplug). Never allocates, never throws.
#include <cstdint>

#include "irbnav/hal/time.hpp"

namespace irbnav::core {

struct SilenceCounters {
  std::uint64_t silences = 0;        ///< Silences begun.
  std::uint64_t recoveries = 0;      ///< Silences ended by a sample.
  hal::DurationUs longest_us = 0;    ///< The longest gap between two samples that was a silence.
};

class SilenceMonitor {
 public:
  explicit SilenceMonitor(hal::DurationUs threshold_us) : threshold_us_(threshold_us) {}

  /// A sample arrived at t_rx_us: ends a silence (counted as a recovery, its gap measured).
  void onSample(hal::TimeUs t_rx_us) {
    if (silent_) {
      silent_ = false;
      ++counters_.recoveries;
      const hal::DurationUs gap = t_rx_us - last_us_;
      if (gap > counters_.longest_us) counters_.longest_us = gap;
    }
    last_us_ = t_rx_us;
    seen_ = true;
  }
  /// At now_us: begins a silence when the last sample is older than the threshold. Returns whether silent.
  bool check(hal::TimeUs now_us) {
    if (seen_ && !silent_ && now_us - last_us_ > threshold_us_) {
      silent_ = true;
      ++counters_.silences;
    }
    return silent_;
  }
  bool silent() const { return silent_; }
  const SilenceCounters& counters() const { return counters_; }

 private:
  hal::DurationUs threshold_us_;
  hal::TimeUs last_us_ = 0;
  bool seen_ = false;
  bool silent_ = false;
  SilenceCounters counters_{};
};

}  // namespace irbnav::core
