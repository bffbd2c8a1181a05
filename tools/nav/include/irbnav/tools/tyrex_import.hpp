#pragma once
/// @file
/// `irbnav import-tyrex`: a Tyrex walk (docs/phone-formats.md, "The Tyrex walks") as irbnav files: imu.csv (the phone's
/// accelerometer and gyroscope merged, time-aligned to the motion capture by the recording's own alignment,
/// specific force in m/s², rad/s, phone axes = body axes) and truth.csv (the rigid body's position in m and
/// attitude q_nb, the room frame taken as ENU as the benchmark does; dropout frames left out and counted).
/// Rotation convention, verified on the data (docs/phone-formats.md): the 9 stored values read row-major are world →
/// body, so q_nb is the quaternion of their transpose.
/// With estimate_lags, each stream's lag behind the motion is estimated against that truth
/// (stream_lags.hpp) and taken off its times before imu.csv is written; the lags are in the file's header
/// and in TyrexImport. Without, the streams keep the recording's alignment (10-27 ms late on these walks).
/// Tools layer: allocates.

#include <string>

#include "irbnav/platform/phone/tyrex_recording.hpp"
#include "irbnav/tools/stream_lags.hpp"

namespace irbnav::tools {

struct TyrexImport {
  std::size_t imu_samples = 0, mocap_frames = 0, dropouts = 0;
  double imu_first_s = 0.0, imu_last_s = 0.0, truth_last_s = 0.0;
  std::string body, imu_csv, truth_csv;
  bool lags_estimated = false;
  StreamLags lags;  ///< When estimated: what was taken off.
};

bool importTyrex(const std::string& run_dir, const std::string& mocap_path, const std::string& out_dir,
                 platform::phone::TyrexGyro gyro, TyrexImport& out, std::string& error, bool estimate_lags = false);

}  // namespace irbnav::tools
