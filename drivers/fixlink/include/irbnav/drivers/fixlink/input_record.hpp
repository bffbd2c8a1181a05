#pragma once
/// @file
/// The rig's input records: what the firmware navigated, as it navigated it, so a host can replay the run
/// (docs/formats.md, "Input records"). Sent on the solution stream's line by the recording firmware image,
/// COBS-framed like the solution records. Little-endian; every double as its IEEE-754 bits, so a host
/// decodes the very values the board used. Never allocates, no Eigen.
///
/// IMU sample, 80 bytes ("IRBI", version 1): 0 magic | 4 version u8 | 5 kind u8 (0 rate, 1 increment) |
///   6 flags u16 | 8 t_meas_us i64 | 16 t_rx_us i64 | 24 f_b or dv_b 3 × f64 | 48 omega_b or dtheta_b 3 × f64 |
///   72 dt_us i64 (increments; 0 for rates)
/// Fix, 104 bytes ("IRBF", version 1): 0 magic | 4 version u8 | 5 has_attitude u8 | 6..7 reserved 0 |
///   8 t_meas_us i64 | 16 t_rx_us i64 | 24 p_n_m 3 × f64 | 48 q_nb 4 × f64 (w, x, y, z) | 80 sigma_pos_m f64 |
///   88 sigma_att_rad f64 | 96 sequence u32 | 100 reserved u32 0
/// Times are the board's clock (the fix's as the fix link mapped it), as the navigators got them.
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbnav/hal/absolute_fix.hpp"
#include "irbnav/hal/imu_sample.hpp"

namespace irbnav::drivers::fixlink {

inline constexpr std::size_t kImuRecordBytes = 80;
inline constexpr std::size_t kFixRecordBytes = 104;

void encodeImuRecord(const hal::ImuSample& s, std::span<std::uint8_t, kImuRecordBytes> out);
/// False when the bytes are not a version-1 IMU record (length, magic, version, kind) or hold what no navigator
/// takes (hal/plausibility.hpp: an untimed or non-finite sample, beyond any IMU's range); `out` untouched then.
bool decodeImuRecord(std::span<const std::uint8_t> bytes, hal::ImuSample& out);

void encodeFixRecord(const hal::AbsoluteFix& f, std::span<std::uint8_t, kFixRecordBytes> out);
/// False when the bytes are not a version-1 fix record (length, magic, version, flag, reserved bytes) or hold
/// an implausible fix (hal::checkFix with the default FixLimits: times, finite values, area, σ, |q|).
bool decodeFixRecord(std::span<const std::uint8_t> bytes, hal::AbsoluteFix& out);

}  // namespace irbnav::drivers::fixlink
