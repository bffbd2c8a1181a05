#pragma once
/// @file
/// ImuInput: the IMU recording a replay reads, whatever its format, as one time-ordered stream of IMU
/// samples and (for a GX3-35 capture) the device's own attitude.
///  - `mip`: a GX3-35 capture (raw `.bin` or timestamped `.irbcap`, docs/formats.md) through the driver's
///    receive path (drivers/gx3). Time base: the device's internal timestamp (0x80 0x0E), unwrapped, t = 0 at
///    the capture's first AHRS packet; host receive times are ignored, so a replay is on the device clock
///    like the fixes a user makes from it. Corrupt bytes are counted by the framing and skipped.
///  - the phone formats and irbnav's IMU CSV through platform/phone (docs/phone-formats.md), on the file's
///    own time base.
/// `auto` picks `mip` for a file that starts with the capture magic or a MIP sync (0x75 0x65), else the
/// phone readers' detection (which names the candidates it tried when nothing matches).
/// Tools layer: allocates, never throws.

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"
#include "irbnav/drivers/phone_mems/imu_stream_merger.hpp"
#include "irbnav/hal/attitude_sample.hpp"
#include "irbnav/hal/imu_sample.hpp"

namespace irbnav::tools {

struct InputEvent {
  enum class Kind : std::uint8_t { kImu, kAttitude } kind = Kind::kImu;
  hal::ImuSample imu{};
  hal::AttitudeSample attitude{};
};

class ImuInput {
 public:
  virtual ~ImuInput() = default;
  /// The next event; false at the end (error() empty) or on unreadable input (error() set).
  virtual bool next(InputEvent& out) = 0;
  virtual const std::string& error() const = 0;
  /// Bytes consumed so far and the input's total size (for progress).
  virtual std::uint64_t bytesDone() const = 0;
  virtual std::uint64_t bytesTotal() const = 0;
  /// What was read and dropped, one line per item, for the summary.
  virtual std::vector<std::string> report() const = 0;
  /// "mip", "irbnav", "androsensor", ...
  virtual std::string formatName() const = 0;
};

struct InputOptions {
  std::vector<std::string> files;  ///< One file (Sensor Logger: accelerometer and gyroscope files).
  std::string format = "auto";     ///< auto|mip|csv|androsensor|sensorlog|sensorlogger|phyphox
  bool prefer_increments = false;  ///< mip: use Δθ/Δv when a packet has both pairs.
  /// Phone formats: each stream's lag behind the motion, taken off its times (PhoneSourceConfig; estimate
  /// them with `irbnav stream-lags`). A MIP capture is on one device clock: non-zero lags are refused.
  hal::DurationUs accel_lag_us = 0, gyro_lag_us = 0;
  /// Readings beyond their sensor's range times this are skipped and counted (hal/plausibility.hpp).
  double range_margin = hal::kDefaultRangeMargin;
};

/// The GX3-35 receive path's configuration as a replay uses it, and the live run too (so a live record
/// replays to the same bits).
drivers::gx3::Gx3DecoderConfig replayDecoderConfig(bool prefer_increments, double range_margin);

/// "implausible readings skipped: …": a phone merge's readings beyond their sensor's range, by sensor, with the
/// limits they were judged by (the summaries of `replay`, `phone` and the live phone link).
std::string implausibleReadingsText(const drivers::phone_mems::MergerCounters& m, const hal::ImuLimits& limits);

/// The format names `--format` accepts.
const std::vector<std::string>& inputFormatNames();

/// Opens the input; nullptr with `error` (a missing file, an undetectable format).
std::unique_ptr<ImuInput> openImuInput(const InputOptions& options, std::string& error);

/// A recording held in memory (read once, replayed many times: `irbnav table`, denoised replays).
class MemoryImuInput final : public ImuInput {
 public:
  explicit MemoryImuInput(const std::vector<InputEvent>& events, std::string format = "memory")
      : events_(events), format_(std::move(format)) {}
  bool next(InputEvent& out) override;
  const std::string& error() const override { return error_; }
  std::uint64_t bytesDone() const override { return i_; }
  std::uint64_t bytesTotal() const override { return events_.size(); }
  std::vector<std::string> report() const override { return {}; }
  std::string formatName() const override { return format_; }

 private:
  const std::vector<InputEvent>& events_;
  std::string format_, error_;
  std::size_t i_ = 0;
};

/// Reads every event of `in` into `out`. False with `error` when the input broke.
bool readAllEvents(ImuInput& in, std::vector<InputEvent>& out, std::string& error);
/// Reads the rate samples (hal::ImuKind::kRate) of every IMU event of `in` into `out` (the estimators against a
/// reference: stream lags, lever arm). False with `error` when the input broke.
bool readRateSamples(ImuInput& in, std::vector<hal::ImuSample>& out, std::string& error);

}  // namespace irbnav::tools
