#pragma once
/// @file
/// PhoneRecordingSource: a phone app's recording (one file, or one file per sensor for Sensor Logger) as a
/// hal::ImuSource, read line by line in bounded memory (a multi-hour file never sits in memory: one line and
/// the merger's fixed buffers). The format is detected from the header unless given; decoding and the
/// accelerometer/gyroscope merge are drivers/phone_mems. t_rx_us of every sample is unknown (a recording).
///
/// Errors stop the source with poll() = kIoError and error() = "<file>:<line>: column <n> '<name>': expected
/// <what>, found '<text>'" (or the detection failure, naming the formats tried). Each file is read once
/// (platform/posix/input_file.hpp): a pipe works; LF, CR LF and lone CR line ends all read; a line over 64 KiB,
/// or a data row with more fields than its header, is an error naming the line. By default a sensor time that
/// goes backwards is such an error (an unsorted file); with `allow_unsorted` it is dropped and counted instead.
/// Duplicated readings (SensorLog repeats a sensor's last reading on every row) are dropped and counted.
/// Counts of everything read, dropped and merged: counters().

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "irbnav/drivers/phone_mems/imu_stream_merger.hpp"
#include "irbnav/drivers/phone_mems/phone_format.hpp"
#include "irbnav/hal/imu_source.hpp"
#include "irbnav/platform/posix/input_file.hpp"

namespace irbnav::platform::phone {

struct PhoneSourceConfig {
  std::vector<std::string> files;  ///< One recording, or Sensor Logger's accelerometer and gyroscope files.
  drivers::phone_mems::PhoneFormat format = drivers::phone_mems::PhoneFormat::kAuto;
  drivers::phone_mems::PhonePlatform platform = drivers::phone_mems::PhonePlatform::kUnknown;
  std::int64_t max_gap_us = 100'000;  ///< Merge: no interpolation across a longer accelerometer step.
  bool allow_unsorted = false;
  /// Header-less recordings (Tyrex): one plan per file, used instead of reading a header line.
  std::vector<drivers::phone_mems::RowPlan> plans;
  /// Added to every time (a recording's alignment to another time base, e.g. Tyrex's motion capture).
  std::int64_t time_offset_us = 0;
  /// Each stream's lag behind the motion (method-notes.md: a phone's accelerometer and gyroscope are each
  /// 10-25 ms late even on an aligned clock): a reading stamped t (after time_offset_us) was true at t - lag.
  /// Estimate them against a reference with `irbnav stream-lags` (tools/nav/stream_lags.hpp).
  std::int64_t accel_lag_us = 0, gyro_lag_us = 0;
  /// Readings beyond the sensor's range times this are dropped and counted (hal/plausibility.hpp).
  double range_margin = hal::kDefaultRangeMargin;
  /// Phone axes → body axes, row-major (v_b = R · v_phone); identity by default (docs/phone-formats.md).
  std::array<double, 9> r_body_phone{1, 0, 0, 0, 1, 0, 0, 0, 1};
};

struct PhoneSourceCounters {
  std::uint64_t lines = 0, blank_lines = 0, no_value = 0, unsorted_dropped = 0;
  std::uint64_t bytes = 0;  ///< Of the data lines read so far (for progress).
};

class PhoneRecordingSource final : public hal::ImuSource {
 public:
  PhoneRecordingSource();
  ~PhoneRecordingSource();
  PhoneRecordingSource(const PhoneRecordingSource&) = delete;
  PhoneRecordingSource& operator=(const PhoneRecordingSource&) = delete;

  /// Opens the files and reads their headers. False with error().
  bool open(const PhoneSourceConfig& config);
  /// The same, with the first file already open (its format detected on its prefix: read once, so a pipe works).
  bool open(const PhoneSourceConfig& config, std::unique_ptr<posix::InputFile> first);
  /// Bytes of all the files together (0 when a pipe's is unknown), for progress.
  std::uint64_t sizeBytes() const;
  /// kOk with a merged sample; kDisconnected at the end of the recording; kIoError on bad input (error()).
  hal::Status poll(hal::ImuSample& out) override;

  const std::string& error() const { return error_; }
  const drivers::phone_mems::MergerCounters& merged() const { return merger_.counters(); }
  /// The range readings are judged by (drivers::phone_mems::imuLimitsOf the first file's format).
  const hal::ImuLimits& mergerLimits() const { return merger_.limits(); }
  const PhoneSourceCounters& counters() const { return counters_; }
  /// The plan of file i (format, columns, time base).
  const drivers::phone_mems::RowPlan& plan(std::size_t i) const;
  std::size_t files() const;

 private:
  struct File;
  bool readNext(File& f);  // the next decoded samples of f into its pending list; false at EOF or error
  bool feedOne();          // moves the earliest pending sample into the merger; false when all are done

  PhoneSourceConfig config_;
  std::vector<std::unique_ptr<File>> files_;
  drivers::phone_mems::ImuStreamMerger merger_;
  std::string error_;
  PhoneSourceCounters counters_{};
  bool failed_ = false, finished_ = false;
};

}  // namespace irbnav::platform::phone
