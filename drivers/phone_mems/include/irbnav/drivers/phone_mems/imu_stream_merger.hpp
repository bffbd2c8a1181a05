#pragma once
/// @file
/// ImuStreamMerger: puts a phone's accelerometer and gyroscope, which arrive on their own clocks and rates,
/// onto one stream of hal::ImuSample (kRate), one sample per gyro reading.
///
/// Rule: each output sample is taken at a gyro time t; its specific force is the linear interpolation of the
/// two accelerometer readings bracketing t (or the reading at t exactly), provided they are at most
/// max_gap_us apart. Error of the rule: |e| ≤ Δt²/8 · max|d²f/dt²| over the bracket; for a handheld walk
/// (2 m/s² at 2 Hz, d²f/dt² ≈ 320 m/s⁴) that is 4 mm/s² at Δt = 10 ms and 16 mm/s² at 20 ms, below the
/// phones' own noise (Table 2: 0.02-0.06 m/s² RMS). The gyro is not interpolated: its time is the sample's.
/// Samples are flagged kImuFlagInterpolated when interpolated, kImuFlagAfterGap after a gyro gap.
/// Per sensor, a reading at the same time as the previous one is a duplicate, one before it goes backwards:
/// both are dropped and counted. A gyro reading with no accelerometer bracket (before the first accel, after
/// the last, or across an accelerometer gap) is dropped and counted. Linear acceleration (gravity removed)
/// is not a specific force: it is refused and counted.
/// A reading beyond its sensor's range (setLimits; hal/plausibility.hpp) or with a time beyond ±2^52 µs is not a
/// reading the sensor can have made: dropped and counted by reason before anything else (the accelerometer
/// is then interpolated across it).
/// Input order: each sensor in its own time order; the two sensors interleaved roughly by time (a reader of
/// two files interleaves by next time stamp). Fixed buffers; never allocates.

#include <array>
#include <cstdint>

#include "irbnav/drivers/phone_mems/phone_row.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/plausibility.hpp"

namespace irbnav::drivers::phone_mems {

struct MergerCounters {
  std::uint64_t accel_in = 0, gyro_in = 0;
  std::uint64_t accel_duplicates = 0, gyro_duplicates = 0;
  std::uint64_t accel_backwards = 0, gyro_backwards = 0;
  std::uint64_t accel_gaps = 0, gyro_gaps = 0;  ///< Steps longer than max_gap_us.
  std::uint64_t unmatched_gyro = 0;             ///< Gyro readings without an accelerometer bracket.
  std::uint64_t overflow = 0;                   ///< Readings dropped because the other sensor lagged too far.
  std::uint64_t linear_refused = 0;
  std::uint64_t accel_beyond_range = 0, gyro_beyond_range = 0;  ///< Beyond the limits, or non-finite.
  std::uint64_t time_out_of_range = 0;                           ///< A time beyond ±2^52 µs.
  std::uint64_t imu_out = 0, interpolated = 0;
};

class ImuStreamMerger {
 public:
  static constexpr std::size_t kBuffer = 512;
  explicit ImuStreamMerger(std::int64_t max_gap_us = 100'000) : max_gap_us_(max_gap_us) {}

  /// The sensor's range with its margin (default: any sensor's, hal::kAnyImuRange × 1.1).
  void setLimits(const hal::ImuLimits& limits) { limits_ = limits; }
  const hal::ImuLimits& limits() const { return limits_; }

  /// One reading (accelerometer or gyroscope, SI).
  void push(const SensorSample& s);
  /// The next merged sample, when its accelerometer bracket is known.
  bool pop(hal::ImuSample& out);
  /// No more input: what cannot be bracketed any more is dropped (counted).
  void finish();

  const MergerCounters& counters() const { return counters_; }

 private:
  struct Reading {
    std::int64_t t_us;
    std::array<double, 3> v;
  };
  template <std::size_t N>
  struct Ring {
    std::array<Reading, N> r{};
    std::size_t head = 0, size = 0;
    Reading& at(std::size_t i) { return r[(head + i) % N]; }
    void push(const Reading& x) {
      r[(head + size) % N] = x;
      ++size;
    }
    void popFront() {
      head = (head + 1) % N;
      --size;
    }
  };

  std::int64_t max_gap_us_;
  hal::ImuLimits limits_ = hal::withMargin(hal::kAnyImuRange, hal::kDefaultRangeMargin);
  Ring<kBuffer> accel_{}, gyro_{};
  bool have_accel_ = false, have_gyro_ = false, finished_ = false;
  std::int64_t last_accel_us_ = 0, last_gyro_us_ = 0, last_out_us_ = 0;
  bool gyro_gap_pending_ = false;
  MergerCounters counters_{};
};

}  // namespace irbnav::drivers::phone_mems
