#pragma once
/// @file
/// decodeRow: one data line of a phone recording, through its RowPlan (phone_format.hpp), to at most one
/// accelerometer and one gyroscope sample in SI, each with its own time in µs on the plan's time base.
/// A sensor whose time or values say "no value" (empty, "null", "NaN", or a zero time stamp, as SensorLog
/// writes before a sensor's first reading) yields no sample and is counted by the caller as no_value; anything
/// else that does not read is an error naming the column (0-based index into the header) and what was
/// expected. Pure; never allocates.

#include <array>
#include <cstdint>
#include <string_view>

#include "irbnav/drivers/phone_mems/phone_format.hpp"

namespace irbnav::drivers::phone_mems {

struct SensorSample {
  PhoneSensor sensor = PhoneSensor::kAccelerometer;
  std::int64_t t_us = 0;
  std::array<double, 3> v{};  ///< m/s² (specific force, or linear acceleration if `linear`) or rad/s; phone axes.
  bool linear = false;
};

enum class RowStatus : std::uint8_t {
  kOk,         ///< `count` samples (0, 1 or 2) decoded.
  kBlank,      ///< An empty line: nothing, not an error.
  kTooShort,   ///< Fewer fields than a used column needs.
  kBadNumber,  ///< A value that is not a number.
  kBadTime,    ///< A time that is not a number in the plan's unit.
};

struct RowError {
  int column = -1;                   ///< 0-based column of the offending field.
  const char* expected = "";         ///< What was expected there.
  std::string_view found{};          ///< The field as found (a view into the line).
};

struct RowResult {
  RowStatus status = RowStatus::kOk;
  std::array<SensorSample, 2> samples{};
  std::size_t count = 0;
  std::uint32_t no_value = 0;  ///< Sensors of this row that held no value.
  std::size_t fields = 0;      ///< Fields the row split into (a reader compares it with its header's).
  bool too_many_fields = false;  ///< More than kMaxFields (text_fields.hpp): `fields` is that bound.
  RowError error{};
};

RowResult decodeRow(const RowPlan& plan, std::string_view line);

}  // namespace irbnav::drivers::phone_mems
