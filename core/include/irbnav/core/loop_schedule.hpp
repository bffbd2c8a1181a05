#pragma once
/// @file
/// LoopSchedule: the ticks of a fixed-period loop on its caller's clock (docs/navigator.md, "The timed
/// loop"): when the next tick is due, and the account of every tick. The caller owns the clock (the
/// host's hal::monotonicNow(), the board's SysTick) and passes the time in µs; the schedule never reads a
/// clock, never allocates and never throws.
///
/// A tick is due at first_tick_us + k · period_us. beginTick(now) records its lateness (now − due);
/// endTick(now) its work (now − start), an overrun when the work exceeds the period, and schedules the
/// next tick. A loop behind by more than a period skips the ticks it missed (counted) instead of bursting
/// to catch up: the next tick is then the first due time after now, still on the period's grid.
#include <cstdint>

#include "irbnav/hal/time.hpp"

namespace irbnav::core {

struct LoopScheduleDiagnostics {
  std::uint64_t ticks = 0;           ///< Ticks ended (endTick calls).
  std::uint64_t overruns = 0;        ///< Ticks whose work exceeded the period.
  std::uint64_t skipped_ticks = 0;   ///< Due times passed without a tick (the loop was behind).
  hal::DurationUs worst_lateness_us = 0;  ///< Largest start − due time of a tick.
  hal::DurationUs worst_work_us = 0;      ///< Largest end − start of a tick.
};

class LoopSchedule {
 public:
  /// `period_us` > 0 (a non-positive period is taken as 1 µs). The first tick is due at start()'s time.
  explicit LoopSchedule(hal::DurationUs period_us) : period_us_(period_us > 0 ? period_us : 1) {}

  /// (Re)starts the grid: the first tick is due at first_tick_us; the diagnostics are cleared.
  void start(hal::TimeUs first_tick_us) {
    next_us_ = first_tick_us;
    start_us_ = first_tick_us;
    diag_ = {};
  }
  hal::DurationUs periodUs() const { return period_us_; }
  hal::TimeUs nextTickUs() const { return next_us_; }
  bool due(hal::TimeUs now_us) const { return now_us >= next_us_; }
  /// Time left until the next tick (0 when it is due).
  hal::DurationUs untilNextUs(hal::TimeUs now_us) const { return now_us >= next_us_ ? 0 : next_us_ - now_us; }

  /// A tick starts at now_us. Returns its lateness (negative if the caller starts it early).
  hal::DurationUs beginTick(hal::TimeUs now_us) {
    start_us_ = now_us;
    const hal::DurationUs late = now_us - next_us_;
    if (late > diag_.worst_lateness_us) diag_.worst_lateness_us = late;
    return late;
  }
  /// The tick begun last ends at now_us: its work is counted and the next tick scheduled. Returns the work.
  hal::DurationUs endTick(hal::TimeUs now_us) {
    const hal::DurationUs work = now_us - start_us_;
    ++diag_.ticks;
    if (work > diag_.worst_work_us) diag_.worst_work_us = work;
    if (work > period_us_) ++diag_.overruns;
    next_us_ += period_us_;
    if (next_us_ < now_us) {
      const hal::DurationUs missed = (now_us - next_us_) / period_us_ + 1;
      diag_.skipped_ticks += static_cast<std::uint64_t>(missed);
      next_us_ += missed * period_us_;
    }
    return work;
  }
  const LoopScheduleDiagnostics& diagnostics() const { return diag_; }

 private:
  hal::DurationUs period_us_;
  hal::TimeUs next_us_ = 0;
  hal::TimeUs start_us_ = 0;
  LoopScheduleDiagnostics diag_{};
};

}  // namespace irbnav::core
