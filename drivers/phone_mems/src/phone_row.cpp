#include "irbnav/drivers/phone_mems/phone_row.hpp"

#include <cmath>
#include <cstdint>

namespace irbnav::drivers::phone_mems {

namespace {

bool isNoValue(std::string_view f) { return f.empty() || f == "null" || f == "NaN" || f == "nan" || f == "-"; }

bool readTime(std::string_view f, TimeUnit unit, std::int64_t& t_us) {
  switch (unit) {
    case TimeUnit::kSeconds: return parseSecondsToUs(f, t_us);
    case TimeUnit::kMilliseconds: {
      // Bounded so the conversion cannot overflow (the merger then refuses what is beyond ±2^52 µs).
      constexpr std::int64_t kMaxMs = INT64_MAX / 1000;
      std::int64_t ms;
      if (!parseInt64(f, ms)) {
        // Some exports write fractional milliseconds.
        double d;
        if (!parseDouble(f, d) || !(std::fabs(d) < 9e15)) return false;
        t_us = static_cast<std::int64_t>(d * 1000.0 + (d >= 0 ? 0.5 : -0.5));
        return true;
      }
      if (ms > kMaxMs || ms < -kMaxMs) return false;
      t_us = ms * 1000;
      return true;
    }
    case TimeUnit::kNanoseconds: {
      std::int64_t ns;
      if (!parseInt64(f, ns) || ns > INT64_MAX - 500 || ns < INT64_MIN + 500) return false;
      t_us = (ns + (ns >= 0 ? 500 : -500)) / 1000;  // nearest µs
      return true;
    }
  }
  return false;
}

const char* timeExpectation(TimeUnit unit) {
  switch (unit) {
    case TimeUnit::kSeconds: return "a time in seconds";
    case TimeUnit::kMilliseconds: return "a time in milliseconds";
    case TimeUnit::kNanoseconds: return "an integer time in nanoseconds";
  }
  return "a time";
}

// Decodes one channel; returns false on an error (r.error set), true otherwise (sample appended or no_value).
// With a separator other than ',' a field may use a decimal comma ("9,81"); it is read as a point.
bool channel(const Channel& c, PhoneSensor sensor, const FieldSplit& s, bool decimal_comma, RowResult& r) {
  if (!c.present) return true;
  const int cols[4] = {c.time_col, c.cols[0], c.cols[1], c.cols[2]};
  for (int col : cols) {
    if (static_cast<std::size_t>(col) >= s.count) {
      r.status = RowStatus::kTooShort;
      r.error = {col, "a field here (the row is shorter than the header)", {}};
      return false;
    }
  }
  const std::string_view tf = s.fields[static_cast<std::size_t>(c.time_col)];
  bool empty = isNoValue(tf) || tf == "0";
  for (int k = 0; k < 3 && !empty; ++k) empty = isNoValue(s.fields[static_cast<std::size_t>(c.cols[k])]);
  if (empty) {
    ++r.no_value;
    return true;
  }
  SensorSample out;
  out.sensor = sensor;
  out.linear = c.linear;
  std::array<char, 64> buf{};
  if (!readTime(decimal_comma ? decimalCommaToPoint(tf, buf) : tf, c.time_unit, out.t_us)) {
    r.status = RowStatus::kBadTime;
    r.error = {c.time_col, timeExpectation(c.time_unit), tf};
    return false;
  }
  for (int k = 0; k < 3; ++k) {
    const std::string_view f = s.fields[static_cast<std::size_t>(c.cols[k])];
    double v;
    if (!parseDouble(decimal_comma ? decimalCommaToPoint(f, buf) : f, v)) {
      r.status = RowStatus::kBadNumber;
      r.error = {c.cols[k], "a number", f};
      return false;
    }
    out.v[static_cast<std::size_t>(k)] = v * c.scale;
  }
  r.samples[r.count++] = out;
  return true;
}

}  // namespace

RowResult decodeRow(const RowPlan& plan, std::string_view line) {
  RowResult r;
  if (trimLine(line).empty()) {
    r.status = RowStatus::kBlank;
    return r;
  }
  FieldSplit s;
  splitFields(line, plan.separator, s);
  r.fields = s.count;
  r.too_many_fields = s.too_many;
  const bool decimal_comma = plan.separator != ',';
  if (!channel(plan.accel, PhoneSensor::kAccelerometer, s, decimal_comma, r)) return r;
  if (!channel(plan.gyro, PhoneSensor::kGyroscope, s, decimal_comma, r)) return r;
  return r;
}

}  // namespace irbnav::drivers::phone_mems
