#pragma once
/// @file
/// The solution stream of `irbnav run` (docs/formats.md, "Solution stream"): one message per
/// published solution and one UDP datagram each, in one of three forms: a JSON line, a compact 96-byte
/// little-endian binary record ("IRBS", version 2: 100 bytes), or NMEA-0183 sentences (GGA and HDT) for tools that read them. Frames and units as everywhere: ENU metres,
/// q_nb body → ENU (w, x, y, z), velocity ENU m/s, yaw = heading of the body x axis from north, clockwise,
/// degrees. Times: t_s on the IMU's time base (the record's), t_mono_us on the rig's monotonic clock.
/// Tools layer: allocates the string.

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "irbnav/core/local_geodetic.hpp"
#include "irbnav/drivers/fixlink/solution_record.hpp"

#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

struct SolutionMessage {
  std::uint64_t seq = 0;          ///< Per run, from 0, +1 per message: a listener sees losses.
  hal::TimeUs t_mono_us = 0;      ///< The solution's time on the rig's clock.
  TrajectoryRow row{};            ///< Position, attitude, velocity, fix age, status (t_us: IMU time base).
  std::uint64_t fixes_applied = 0;
  std::uint64_t fixes_rejected = 0;
  bool corrected = false;         ///< Sent at once because a fix was applied (else on the rate).
};

/// {"seq":…,"t_s":…,"t_mono_us":…,"status":"tracking","valid":true,"p_enu_m":[…],"v_enu_mps":[…],
///  "q_nb":[…],"yaw_deg":…,"fix_age_s":…,"r95_m":…,"fixes_applied":…,"fixes_rejected":…,"corrected":false}
/// Position, velocity and attitude are null while not valid; fix_age_s is null before the first fix; r95_m
/// (the horizontal 95 % radius, m) is null without a radius.
std::string formatSolutionJson(const SolutionMessage& m);

/// The heading of the body x axis, degrees from north, clockwise, in [0, 360).
double headingDeg(const Eigen::Quaterniond& q_nb);

/// The binary form: the driver's solution record (drivers/fixlink/solution_record.hpp has the layout),
/// 100 bytes, version 2; the decoder also reads version 1's 96 bytes (no radius).
inline constexpr std::size_t kSolutionBinaryBytes = drivers::fixlink::kSolutionRecordBytes;
inline constexpr std::size_t kSolutionBinaryV1Bytes = drivers::fixlink::kSolutionRecordV1Bytes;
void encodeSolutionBinary(const SolutionMessage& m, std::span<std::uint8_t, kSolutionBinaryBytes> out);
/// False when the bytes are not a version-2 record, or a version-1 one (of 96 bytes: read without a radius)
/// (length, magic, version, reserved bits, a radius flagged known outside 0 to 1e6 m: hal/plausibility.hpp).
bool decodeSolutionBinary(std::span<const std::uint8_t> bytes, SolutionMessage& out);

/// NMEA-0183: a GGA (position; quality 6 = estimated, dead reckoning, or 0 = invalid; satellites 00; the
/// ellipsoidal height as the altitude and 0 geoid separation) and an HDT (true heading) sentence, each ending
/// in CR LF, talker "GP" (what most readers expect). `utc_s` is the UTC time of day of the solution, s.
/// The ENU frame's origin is `origin` (flat-earth, core/local_geodetic.hpp).
std::string formatSolutionNmea(const SolutionMessage& m, const core::GeodeticPoint& origin, double utc_s);
/// "$<body>*HH\r\n": the XOR checksum of the body (NMEA-0183 §5.3).
std::string nmeaSentence(const std::string& body);

}  // namespace irbnav::tools
