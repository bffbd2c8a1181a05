#include "irbnav/drivers/phone_mems/phone_format.hpp"

namespace irbnav::drivers::phone_mems {

namespace {

constexpr double kG = 9.80665;  // g to m/s² (the apps' own factor for CoreMotion's g)

bool startsWith(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

/// Column whose name is `name` exactly, or `name` followed by a unit in parentheses or a space.
int findColumn(const FieldSplit& h, std::string_view name) {
  for (std::size_t i = 0; i < h.count; ++i) {
    const std::string_view f = h.fields[i];
    if (f == name) return static_cast<int>(i);
    if (startsWith(f, name) && f.size() > name.size() && (f[name.size()] == '(' || f[name.size()] == ' ')) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

bool anyStartsWith(const FieldSplit& h, std::string_view p) {
  for (std::size_t i = 0; i < h.count; ++i) {
    if (startsWith(h.fields[i], p)) return true;
  }
  return false;
}

struct Builder {
  const FieldSplit& h;
  PlanResult& r;
  // Fills a channel from column names; false (and r.missing) if one is absent.
  bool channel(Channel& c, std::string_view time, TimeUnit unit, std::string_view x, std::string_view y,
               std::string_view z, double scale) {
    const std::string_view names[4] = {time, x, y, z};
    int cols[4];
    for (int i = 0; i < 4; ++i) {
      cols[i] = findColumn(h, names[i]);
      if (cols[i] < 0) {
        r.status = PlanStatus::kMissingColumn;
        r.missing = names[i];
        return false;
      }
    }
    c.present = true;
    c.time_col = cols[0];
    c.time_unit = unit;
    c.cols = {cols[1], cols[2], cols[3]};
    c.scale = scale;
    return true;
  }
};

PhoneFormat detect(const FieldSplit& h, std::string_view file_name) {
  if (h.count >= 4 && h.fields[0] == "t_s" && h.fields[1] == "ax_mps2") return PhoneFormat::kIrbnavCsv;
  if (findColumn(h, "Time since start in ms") >= 0 || anyStartsWith(h, "ACCELEROMETER X")) return PhoneFormat::kAndroSensor;
  if (findColumn(h, "loggingTime") >= 0 || findColumn(h, "accelerometerAccelerationX") >= 0) return PhoneFormat::kSensorLog;
  if (findColumn(h, "time") == 0 && findColumn(h, "seconds_elapsed") == 1 && findColumn(h, "x") >= 0) {
    return PhoneFormat::kSensorLogger;
  }
  if (findColumn(h, "Time") >= 0 && (anyStartsWith(h, "Acceleration x") || anyStartsWith(h, "Linear Acceleration x") ||
                                     anyStartsWith(h, "Gyroscope x"))) {
    return PhoneFormat::kPhyphox;
  }
  (void)file_name;
  return PhoneFormat::kAuto;
}

bool contains(std::string_view s, std::string_view p) { return s.find(p) != std::string_view::npos; }

}  // namespace

const char* phoneFormatName(PhoneFormat f) {
  switch (f) {
    case PhoneFormat::kAuto: return "auto";
    case PhoneFormat::kIrbnavCsv: return "irbnav";
    case PhoneFormat::kAndroSensor: return "androsensor";
    case PhoneFormat::kSensorLog: return "sensorlog";
    case PhoneFormat::kSensorLogger: return "sensorlogger";
    case PhoneFormat::kPhyphox: return "phyphox";
  }
  return "unknown";
}

hal::ImuLimits imuLimitsOf(PhoneFormat f, double margin) {
  const hal::ImuLimits& range = f == PhoneFormat::kIrbnavCsv || f == PhoneFormat::kAuto ? hal::kAnyImuRange
                                                                                          : hal::kPhoneImuRange;
  return hal::withMargin(range, margin);
}

bool phoneFormatFromName(std::string_view name, PhoneFormat& out) {
  for (PhoneFormat f : {PhoneFormat::kAuto, PhoneFormat::kIrbnavCsv, PhoneFormat::kAndroSensor, PhoneFormat::kSensorLog,
                        PhoneFormat::kSensorLogger, PhoneFormat::kPhyphox}) {
    if (name == phoneFormatName(f)) {
      out = f;
      return true;
    }
  }
  return false;
}

char detectSeparator(std::string_view header_line) {
  const char candidates[] = {',', ';', '|', '\t'};
  char best = ',';
  std::size_t best_n = 0;
  for (char c : candidates) {
    std::size_t n = 0;
    for (char x : header_line) n += x == c ? 1 : 0;
    if (n > best_n) {
      best = c;
      best_n = n;
    }
  }
  return best;
}

PlanResult planFor(std::string_view header_line, const PlanRequest& req) {
  PlanResult r;
  RowPlan& p = r.plan;
  p.separator = detectSeparator(header_line);
  FieldSplit h;
  splitFields(header_line, p.separator, h);
  p.columns = h.count;
  p.format = req.format == PhoneFormat::kAuto ? detect(h, req.file_name) : req.format;
  Builder b{h, r};
  switch (p.format) {
    case PhoneFormat::kIrbnavCsv:
      p.time_base = "the recording's own origin";
      if (!b.channel(p.accel, "t_s", TimeUnit::kSeconds, "ax_mps2", "ay_mps2", "az_mps2", 1.0)) return r;
      if (!b.channel(p.gyro, "t_s", TimeUnit::kSeconds, "gx_radps", "gy_radps", "gz_radps", 1.0)) return r;
      break;
    case PhoneFormat::kAndroSensor:
      p.time_base = "recording start";
      if (!b.channel(p.accel, "Time since start in ms", TimeUnit::kMilliseconds, "ACCELEROMETER X", "ACCELEROMETER Y",
                     "ACCELEROMETER Z", 1.0)) {
        return r;
      }
      if (findColumn(h, "GYROSCOPE X") >= 0 &&
          !b.channel(p.gyro, "Time since start in ms", TimeUnit::kMilliseconds, "GYROSCOPE X", "GYROSCOPE Y",
                     "GYROSCOPE Z", 1.0)) {
        return r;
      }
      break;
    case PhoneFormat::kSensorLog:
      p.time_base = "phone boot";
      if (findColumn(h, "accelerometerAccelerationX") >= 0 &&
          !b.channel(p.accel, "accelerometerTimestamp_sinceReboot", TimeUnit::kSeconds, "accelerometerAccelerationX",
                     "accelerometerAccelerationY", "accelerometerAccelerationZ", -kG)) {
        return r;
      }
      if (findColumn(h, "gyroRotationX") >= 0 &&
          !b.channel(p.gyro, "gyroTimestamp_sinceReboot", TimeUnit::kSeconds, "gyroRotationX", "gyroRotationY",
                     "gyroRotationZ", 1.0)) {
        return r;
      }
      break;
    case PhoneFormat::kSensorLogger: {
      p.time_base = "Unix epoch";
      const std::string_view f = req.file_name;
      const bool gyro = contains(f, "Gyroscope");
      const bool total = contains(f, "TotalAcceleration");
      const bool uncal_accel = contains(f, "AccelerometerUncalibrated");
      const bool linear = !total && !uncal_accel && contains(f, "Accelerometer");
      if (!gyro && !total && !uncal_accel && !linear) {
        r.status = PlanStatus::kMissingColumn;
        r.missing = "a file name naming the sensor (AccelerometerUncalibrated, TotalAcceleration, Gyroscope…)";
        return r;
      }
      double scale = 1.0;
      if (uncal_accel) {
        if (req.platform == PhonePlatform::kUnknown) {
          r.status = PlanStatus::kNeedPlatform;
          return r;
        }
        scale = req.platform == PhonePlatform::kIos ? -kG : 1.0;  // g with CoreMotion's sign on iOS
      }
      Channel& c = gyro ? p.gyro : p.accel;
      if (!b.channel(c, "time", TimeUnit::kNanoseconds, "x", "y", "z", scale)) return r;
      c.linear = linear;
      break;
    }
    case PhoneFormat::kPhyphox:
      p.time_base = "experiment start";
      if (anyStartsWith(h, "Acceleration x")) {
        if (!b.channel(p.accel, "Time", TimeUnit::kSeconds, "Acceleration x", "Acceleration y", "Acceleration z", 1.0)) {
          return r;
        }
      } else if (anyStartsWith(h, "Linear Acceleration x")) {
        if (!b.channel(p.accel, "Time", TimeUnit::kSeconds, "Linear Acceleration x", "Linear Acceleration y",
                       "Linear Acceleration z", 1.0)) {
          return r;
        }
        p.accel.linear = true;
      }
      if (anyStartsWith(h, "Gyroscope x") &&
          !b.channel(p.gyro, "Time", TimeUnit::kSeconds, "Gyroscope x", "Gyroscope y", "Gyroscope z", 1.0)) {
        return r;
      }
      break;
    case PhoneFormat::kAuto:
      r.status = PlanStatus::kUnknownFormat;
      return r;
  }
  if (!p.accel.present && !p.gyro.present) {
    r.status = PlanStatus::kMissingColumn;
    r.missing = "accelerometer or gyroscope columns";
  }
  return r;
}

}  // namespace irbnav::drivers::phone_mems
