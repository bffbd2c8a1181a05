#pragma once
/// @file
/// TickUnwrapper: turns a free-running unsigned 32-bit device tick counter into int64 µs, explicitly.
///
/// The GX3-35's internal timestamp (AHRS field 0x80 0x0E) is a U32 of 16 µs ticks, 62,500 per second,
/// that wraps every 2³²/62,500 = 68,719.476736 s (docs/mip-protocol.md §6; DCP manual pp. 24, 78).
/// Successive counts are differenced modulo 2³² and read as signed: a forward step of less than 2³¹ ticks
/// (9.5 h at 62,500 Hz) is a forward step across any number of wraps; a larger one is read as the counter
/// going backwards (a reset by the AHRS Timestamp command 0x0C 0x36), applied and counted.
/// Time is relative to the first count seen (t = 0 µs there) unless an origin is given.
/// Never allocates; value type.

#include <cstdint>

#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::gx3 {

inline constexpr std::uint32_t kGx3TicksPerSecond = 62'500;

class TickUnwrapper {
 public:
  explicit constexpr TickUnwrapper(std::uint32_t ticks_per_second, hal::TimeUs origin_us = 0)
      : ticks_per_second_(ticks_per_second), origin_us_(origin_us) {}

  /// Unwraps one count; returns its time in µs on origin + (ticks since the first count).
  hal::TimeUs unwrap(std::uint32_t ticks);

  std::uint32_t wraps() const { return wraps_; }                  ///< Forward passes through 2³².
  std::uint32_t backwardSteps() const { return backward_steps_; }  ///< Counts that went backwards.
  bool started() const { return started_; }
  void restart() { started_ = false; }

 private:
  std::uint32_t ticks_per_second_;
  hal::TimeUs origin_us_;
  bool started_ = false;
  std::uint32_t last_ = 0;
  std::int64_t total_ticks_ = 0;
  std::uint32_t wraps_ = 0;
  std::uint32_t backward_steps_ = 0;
};

}  // namespace irbnav::drivers::gx3
