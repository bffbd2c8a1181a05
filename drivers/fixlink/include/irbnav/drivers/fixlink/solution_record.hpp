#pragma once
/// @file
/// The solution record: the rig's navigation solution as 100 little-endian bytes ("IRBS", version 2;
/// docs/formats.md, "Solution stream", `binary`), the same on the host's UDP stream (`irbnav run
/// --solution-format binary`) and on the firmware's serial line, which `irbnav listen` reads. Frames and
/// units as everywhere: ENU metres, q_nb body → ENU (w, x, y, z), velocity ENU m/s; t_us on the IMU's time
/// base, t_mono_us on the rig's clock. Never allocates, no Eigen (the firmware links it).
///
///   0 magic "IRBS" | 4 version u8 (2) | 5 status u8 (0 initialising, 1 tracking, 2 coasting, 3 lost, 255 other)
///   6 flags u8: bit 0 valid, bit 1 corrected, bit 2 fix age known, bit 3 radius known | 7 reserved u8 (0)
///   8 seq u64 | 16 t_mono_us i64 | 24 t_us i64 | 32 position ENU f64 × 3, m (0 when not valid)
///   56 velocity ENU f32 × 3, m/s | 68 q_nb f32 × 4 | 84 fix age f32, s (−1 unknown)
///   88 fixes applied u32 | 92 fixes rejected u32 | 96 horizontal 95 % radius f32, m (−1 unknown)
/// Version 1 was the first 96 bytes (no radius, flag bit 3 zero); the decoder still reads it.
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::fixlink {

inline constexpr std::size_t kSolutionRecordBytes = 100;
inline constexpr std::size_t kSolutionRecordV1Bytes = 96;

enum class SolutionStatus : std::uint8_t { kInitialising = 0, kTracking = 1, kCoasting = 2, kLost = 3, kOther = 255 };

struct SolutionRecord {
  std::uint64_t seq = 0;             ///< Per run, from 0, +1 per record: a listener sees losses.
  hal::TimeUs t_mono_us = 0;         ///< The solution's time on the rig's clock.
  hal::TimeUs t_us = 0;              ///< The same instant on the IMU's time base.
  SolutionStatus status = SolutionStatus::kInitialising;
  bool valid = false;                ///< Position, velocity and attitude hold (encoded as 0 / identity if not).
  bool corrected = false;            ///< Sent at once because a fix was applied.
  double p_n_m[3] = {0.0, 0.0, 0.0};
  float v_n_mps[3] = {0.0f, 0.0f, 0.0f};
  float q_nb[4] = {1.0f, 0.0f, 0.0f, 0.0f};  ///< w, x, y, z
  float fix_age_s = -1.0f;           ///< < 0: no fix yet.
  std::uint32_t fixes_applied = 0;
  std::uint32_t fixes_rejected = 0;
  float r95_m = -1.0f;               ///< < 0: no radius (encoded only when valid and plausible).
};

/// Writes the version-2 record. The radius is flagged known only for a valid record with a plausible
/// radius (hal/plausibility.hpp); an invalid record carries zero position and velocity, identity attitude.
void encodeSolutionRecord(const SolutionRecord& r, std::span<std::uint8_t, kSolutionRecordBytes> out);
/// False when the bytes are neither a version-2 record nor a version-1 one of 96 bytes (length, magic,
/// version, reserved bits, a radius flagged known outside 0 to 1e6 m, a time beyond ±2^52 µs, a valid
/// position not finite or beyond ±2e7 m on an axis); `out` is then unchanged. An invalid record's t_us may be
/// hal::kTimeUnknownUs (a navigator before its first sample); a valid record's may not.
bool decodeSolutionRecord(std::span<const std::uint8_t> bytes, SolutionRecord& out);

}  // namespace irbnav::drivers::fixlink
