#pragma once
// --accel-lag-ms and --gyro-lag-ms, shared by the commands that read a phone's samples (replay, table,
// stream-lags, run): each stream's lag behind the motion, taken off its times (tools/nav/imu_input.hpp,
// docs/phone-formats.md).
#include <cmath>

#include <CLI/CLI.hpp>

#include "finite_range.hpp"
#include "irbnav/tools/imu_input.hpp"

namespace irbnav::tools {

inline void addStreamLagOptions(CLI::App* cmd, hal::DurationUs& accel_lag_us, hal::DurationUs& gyro_lag_us) {
  const auto to_us = [](double ms) { return static_cast<hal::DurationUs>(std::llround(ms * 1000.0)); };
  cmd->add_option_function<double>(
         "--accel-lag-ms", [&accel_lag_us, to_us](double ms) { accel_lag_us = to_us(ms); },
         "Phone recordings: the accelerometer's lag behind the motion, taken off its times, ms (see stream-lags)")
      ->check(finiteRange(-1000.0, 1000.0));
  cmd->add_option_function<double>(
         "--gyro-lag-ms", [&gyro_lag_us, to_us](double ms) { gyro_lag_us = to_us(ms); },
         "Phone recordings: the gyroscope's lag behind the motion, taken off its times, ms")
      ->check(finiteRange(-1000.0, 1000.0));
}

inline void addStreamLagOptions(CLI::App* cmd, InputOptions& in) {
  addStreamLagOptions(cmd, in.accel_lag_us, in.gyro_lag_us);
}

}  // namespace irbnav::tools
