#pragma once
/// @file
/// The phone apps' recording formats (docs/phone-formats.md) and how
/// their columns become inertial samples. A RowPlan says, for one file, where the time and the three axes of
/// each sensor are, how to turn them into SI (specific force in m/s², angular rate in rad/s, phone axes) and
/// on which time base. Plans come from the header line (detectFormat / planFor); decodeRow (phone_row.hpp)
/// applies them. Pure; never allocates.
///
/// Units and signs:
///   irbnav CSV   `t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps`: SI, specific force, body frame.
///   AndroSensor  m/s², Android sign (flat: +9.8 on z = specific force); time "Time since start in ms".
///   SensorLog    g with CoreMotion's sign (flat: −1 on z): f = −9.80665 · a; rad/s; both sensors' own
///                `…Timestamp_sinceReboot(s)` columns (one time base).
///   Sensor Logger one file per sensor, `time,seconds_elapsed,z,y,x` (any axis order), time in ns since the
///                epoch; AccelerometerUncalibrated in g with CoreMotion's sign on iOS, m/s² on Android;
///                TotalAcceleration m/s² (Android); Accelerometer has gravity removed (linear, refused as IMU).
///   phyphox      "Time (s)"; "Acceleration x (m/s^2)" is specific force; "Linear Acceleration" has gravity
///                removed (linear); "Gyroscope x (rad/s)".

#include <array>
#include <cstdint>
#include <string_view>

#include "irbnav/drivers/phone_mems/text_fields.hpp"
#include "irbnav/hal/plausibility.hpp"

namespace irbnav::drivers::phone_mems {

enum class PhoneFormat : std::uint8_t { kAuto, kIrbnavCsv, kAndroSensor, kSensorLog, kSensorLogger, kPhyphox };
const char* phoneFormatName(PhoneFormat f);
/// The range its readings must lie in (hal/plausibility.hpp, times `margin`): a phone app's, a phone's MEMS;
/// irbnav's IMU CSV names no sensor, so any sensor's.
hal::ImuLimits imuLimitsOf(PhoneFormat f, double margin = hal::kDefaultRangeMargin);
/// "irbnav", "androsensor", "sensorlog", "sensorlogger", "phyphox" → format; false for anything else.
bool phoneFormatFromName(std::string_view name, PhoneFormat& out);

enum class PhonePlatform : std::uint8_t { kUnknown, kAndroid, kIos };
enum class PhoneSensor : std::uint8_t { kAccelerometer, kGyroscope };
enum class TimeUnit : std::uint8_t { kSeconds, kMilliseconds, kNanoseconds };

/// Where one sensor's values are in a row, and how to make them SI.
struct Channel {
  bool present = false;
  int time_col = -1;
  TimeUnit time_unit = TimeUnit::kSeconds;
  std::array<int, 3> cols{-1, -1, -1};  ///< x, y, z columns.
  double scale = 1.0;                    ///< Multiplies the raw value (g → m/s², sign flips).
  bool linear = false;                   ///< Gravity removed by the phone: not a specific force.
};

struct RowPlan {
  PhoneFormat format = PhoneFormat::kAuto;
  char separator = ',';
  std::size_t columns = 0;  ///< Fields in the header; rows must have at least the ones used.
  Channel accel{}, gyro{};
  const char* time_base = "";  ///< What t = 0 means (for reports): "recording start", "phone boot", "Unix epoch".
};

struct PlanRequest {
  PhoneFormat format = PhoneFormat::kAuto;      ///< kAuto: detect from the header.
  PhonePlatform platform = PhonePlatform::kUnknown;  ///< Needed for Sensor Logger accelerometer units.
  std::string_view file_name{};                 ///< Sensor Logger: which sensor the file holds.
};

enum class PlanStatus : std::uint8_t { kOk, kUnknownFormat, kMissingColumn, kNeedPlatform, kLinearOnly };

struct PlanResult {
  PlanStatus status = PlanStatus::kOk;
  RowPlan plan{};
  std::string_view missing{};  ///< kMissingColumn: the column name looked for.
  /// kUnknownFormat: the formats tried, for the message ("irbnav, androsensor, ...").
  const char* tried = "irbnav, androsensor, sensorlog, sensorlogger, phyphox";
};

/// Reads the header line and builds the plan (detecting the format unless one is requested).
PlanResult planFor(std::string_view header_line, const PlanRequest& request);

/// The separator a header uses: the most frequent of , ; | and tab (',' when none).
char detectSeparator(std::string_view header_line);

}  // namespace irbnav::drivers::phone_mems
