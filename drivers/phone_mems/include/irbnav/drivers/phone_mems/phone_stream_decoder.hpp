#pragma once
/// @file
/// PhoneStreamDecoder: a phone app's text stream, line by line as it arrives (the live phone link of
/// `irbnav run --phone-listen`, docs/live.md), to merged IMU samples. The first non-blank line is the header
/// (its format detected unless one is requested: phone_format.hpp); every later line is a row (phone_row.hpp)
/// whose readings go through the accelerometer/gyroscope merge (imu_stream_merger.hpp), which drops and
/// counts duplicated and backward readings. Unlike a recording, a live stream goes on after a bad line: a
/// row that does not read is counted by reason and skipped. Times are the phone's (its time base).
/// Pure; never allocates; single-threaded.

#include <cstdint>
#include <string_view>

#include "irbnav/drivers/phone_mems/imu_stream_merger.hpp"
#include "irbnav/drivers/phone_mems/phone_format.hpp"
#include "irbnav/drivers/phone_mems/phone_row.hpp"
#include "irbnav/hal/imu_sample.hpp"

namespace irbnav::drivers::phone_mems {

struct PhoneStreamCounters {
  std::uint64_t lines = 0, blank = 0, rows = 0, no_value = 0;
  std::uint64_t too_short = 0, bad_number = 0, bad_time = 0;  ///< Rows skipped, by reason.
  std::uint64_t too_long = 0;                                  ///< Lines over kMaxLineBytes, skipped.
  std::uint64_t before_header = 0;  ///< Lines refused while the header was not understood.
};

enum class StreamLine : std::uint8_t {
  kHeader,     ///< The header: the plan is set.
  kRow,        ///< A row decoded (its readings merged).
  kBlank,
  kSkipped,    ///< A row that does not read, or a line too long: counted, skipped.
  kBadHeader,  ///< The first line is not a header of a known format (planStatus() says why).
};

class PhoneStreamDecoder {
 public:
  static constexpr std::size_t kMaxLineBytes = 4096;

  explicit PhoneStreamDecoder(const PlanRequest& request = PlanRequest{}, std::int64_t max_gap_us = 100'000)
      : request_(request), merger_(max_gap_us) {}

  /// One line, without its end of line (a trailing '\r' is ignored).
  StreamLine line(std::string_view text);
  /// Each stream's lag behind the motion, taken off its times before the merge: a reading stamped t was true
  /// at t − lag (docs/phone-formats.md, "Each stream's lag behind the motion").
  void setStreamLags(std::int64_t accel_lag_us, std::int64_t gyro_lag_us) {
    accel_lag_us_ = accel_lag_us;
    gyro_lag_us_ = gyro_lag_us;
  }
  /// The factor on the sensor's range beyond which a reading is dropped (hal/plausibility.hpp); set before the
  /// header arrives.
  void setRangeMargin(double margin) { range_margin_ = margin; }
  /// The next merged sample.
  bool pop(hal::ImuSample& out) { return merger_.pop(out); }

  bool haveHeader() const { return have_plan_; }
  const RowPlan& plan() const { return plan_; }
  PlanStatus planStatus() const { return plan_status_; }
  const PhoneStreamCounters& counters() const { return counters_; }
  const MergerCounters& merged() const { return merger_.counters(); }

 private:
  PlanRequest request_;
  RowPlan plan_{};
  PlanStatus plan_status_ = PlanStatus::kOk;
  bool have_plan_ = false;
  ImuStreamMerger merger_;
  PhoneStreamCounters counters_{};
  std::int64_t accel_lag_us_ = 0, gyro_lag_us_ = 0;
  double range_margin_ = hal::kDefaultRangeMargin;
};

}  // namespace irbnav::drivers::phone_mems
