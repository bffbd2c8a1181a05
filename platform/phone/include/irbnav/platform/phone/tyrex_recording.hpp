#pragma once
/// @file
/// The Tyrex smartphone walks (Inria; docs/phone-formats.md, "The Tyrex walks"): one folder per recording holding
/// space-separated text files without a header, column 1 the phone time in seconds. This builds the
/// PhoneSourceConfig that reads a folder's accelerometer and gyroscope through PhoneRecordingSource, with the
/// recording's own time alignment applied, so samples are on the motion-capture time base (t = 0 at the
/// first Qualisys frame): reference time = phone time − BootTime (iOS, description.txt) + offset
/// (timeAlignment.txt).
/// Units: iOS accelerometer in g with CoreMotion's sign (f = −9.80665 · a); Android in m/s², specific force.
/// Gyroscope: the raw one (`gyroscope.txt`: iOS raw, Android TYPE_GYROSCOPE_UNCALIBRATED, whose bias columns
/// are ignored) or Android's calibrated one (`gyroscope-calibrated.txt`): chosen explicitly.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "irbnav/platform/phone/phone_recording_source.hpp"

namespace irbnav::platform::phone {

enum class TyrexGyro : std::uint8_t { kRaw, kCalibrated };

/// Fills `out` for the folder `dir`. False with `error` (a missing file, an unreadable alignment).
bool tyrexConfig(const std::string& dir, TyrexGyro gyro, PhoneSourceConfig& out, std::string& error);

/// One motion-capture frame of the rigid body (the phone's handler).
struct TyrexMocapFrame {
  std::int64_t t_us = 0;           ///< frame index / frame rate: the reference time base (t = 0 at frame 0).
  bool valid = false;              ///< False for a marker dropout (NaN in the export).
  std::array<double, 3> p_m{};     ///< Position in the room frame, m (the export's mm / 1000).
  std::array<double, 9> r_wb{};    ///< Rotations as stored, read row-major: world → body (SOURCE.md).
};

struct TyrexMocap {
  double frame_rate_hz = 0.0;
  std::string body;                ///< The rigid body's name.
  std::vector<TyrexMocapFrame> frames;
  std::size_t dropouts = 0;
};

/// Reads a Qualisys export: the `.mat` (MATLAB level 5, mat_v5_reader.hpp: RigidBodies.Positions, .Rotations,
/// FrameRate; the first rigid body) or the derived `qualisys-csv/*.csv` (SOURCE.md). False with `error`.
bool readTyrexMocap(const std::string& path, TyrexMocap& out, std::string& error);

}  // namespace irbnav::platform::phone
