#pragma once
// Where `irbnav run` gets its IMU samples (docs/live.md): a GX3-35 on a serial port (brought up, read
// through the recording decorator, reconnected after an unplug); a phone streaming its app's text lines
// over UDP (the live phone link); or a recording (a phone app's file or irbnav IMU CSV) released in real
// time, the phone's stand-in on the bench. Each feeds the LiveNavigator
// and, when recording, writes what `irbnav replay` needs to give the same solution again.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "irbnav/tools/imu_input.hpp"
#include "irbnav/tools/live_navigator.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

struct LiveSourceOptions {
  std::string port;            ///< A GX3-35 ...
  std::uint32_t baud = 115200;
  std::uint16_t rate_hz = 0;
  bool increments = false;
  std::vector<std::string> imu;  ///< ... or a recording, paced in real time ...
  std::string imu_format = "auto";  ///< (also the phone stream's format)
  std::string phone_listen;      ///< ... or a phone's text stream on this UDP endpoint.
  bool allow_remote = false;     ///< The phone stream from a non-loopback address.
  /// Phone stream or recording only (run refuses them with a port): each stream's lag, taken off.
  hal::DurationUs accel_lag_us = 0, gyro_lag_us = 0;
  double range_margin = hal::kDefaultRangeMargin;  ///< Readings beyond the sensor range times this are skipped.
  std::string record_dir;        ///< Empty: no record.
};

class LiveSource {
 public:
  virtual ~LiveSource() = default;
  /// Opens and starts the source; false with the reason printed.
  virtual bool start(LiveNavigator& live) = 0;
  /// Feeds the navigator everything available at `now` (rig clock). False once the source has ended.
  virtual bool poll(LiveNavigator& live, hal::TimeUs now) = 0;
  /// At the stop: whatever was already received goes to the navigator; the record is closed.
  virtual bool finish(LiveNavigator& live, std::string& error) = 0;
  /// "the GX3-35 on /dev/ttyACM0 at 115200 baud", "walk/imu.csv (irbnav), paced in real time"
  virtual std::string describe() const = 0;
  /// The `irbnav replay` arguments (within the record folder) that read the record's IMU data.
  virtual std::string replayInputArguments() const = 0;
  virtual std::uint64_t reconnects() const { return 0; }
  /// One line for the summary, or empty.
  virtual std::string report() const { return std::string(); }
};

/// The GX3-35 (options.port), the phone stream (phone_listen) or the recording (imu); nullptr with `error`
/// unless exactly one is given.
std::unique_ptr<LiveSource> makeLiveSource(const LiveSourceOptions& options, std::string& error);

}  // namespace irbnav::tools
