#pragma once
/// @file
/// The one time base of irbnav: signed 64-bit integer microseconds (docs/conventions.md, "Time").
///
/// Every timestamp in irbnav is a TimeUs on the host's (or the replayed capture's) monotonic time base.
/// Device tick counters are converted and unwrapped explicitly by their drivers before they become a TimeUs.
/// Seconds appear only at I/O edges and inside the numerics, after a difference of two TimeUs.
/// An int64 of microseconds spans ±292,000 years: no wrap is possible on this type.

#include <cstdint>

namespace irbnav::hal {

using TimeUs = std::int64_t;      ///< A point in time, µs on the monotonic time base.
using DurationUs = std::int64_t;  ///< A signed difference of two TimeUs, µs.

/// Marks a time that is not known (for example t_rx_us of a synthetic sample).
inline constexpr TimeUs kTimeUnknownUs = INT64_MIN;

inline constexpr DurationUs kUsPerMs = 1000;
inline constexpr DurationUs kUsPerS = 1000 * 1000;

/// Seconds from a duration. Exact for |d| < 2^53 µs (285 years).
constexpr double durationToSeconds(DurationUs d_us) { return static_cast<double>(d_us) * 1e-6; }

/// Nearest duration to a time in seconds (rounds half away from zero).
constexpr DurationUs secondsToDuration(double t_s) {
  const double us = t_s * 1e6;
  return static_cast<DurationUs>(us < 0.0 ? us - 0.5 : us + 0.5);
}

/// The low 32 bits of a time (what a byte ring keeps to halve its times' memory).
constexpr std::uint32_t timeLow32Us(TimeUs t_us) { return static_cast<std::uint32_t>(static_cast<std::uint64_t>(t_us)); }

/// The full time whose low 32 bits are `low_us`, the nearest to `now_us`: exact when that time lies within
/// 2^31 µs (35.8 minutes) of now_us, before or after it (a time stamped by another clock read, in an interrupt,
/// may be a little ahead of the reader's now).
constexpr TimeUs widenTimeLow32Us(std::uint32_t low_us, TimeUs now_us) {
  const auto delta_us = static_cast<std::int32_t>(low_us - timeLow32Us(now_us));  // modulo 2^32, signed
  return now_us + static_cast<DurationUs>(delta_us);
}

}  // namespace irbnav::hal
