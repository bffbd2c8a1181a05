#pragma once
/// @file
/// The rig's status record: what the firmware counted so far, as 120 little-endian bytes ("IRBT", version 2;
/// docs/formats.md, "Status record"), sent on the solution stream's line beside the solution records, once a
/// second. Every count is since the start, saturated at 2³² − 1; times are µs. Never allocates, no Eigen.
///
///   0 magic "IRBT" | 4 version u8 (1) | 5..7 reserved u8 (0) | 8 t_mono_us i64 (when the record was made)
///   16 samples navigated | 20 UART0 bytes received | 24 UART0 bytes lost (the UART's overruns and the ring's)
///   28 MIP checksum failures | 32 MIP bytes skipped | 36 fixes accepted by the link | 40 fixes refused by it
///   44 fixes applied by the filter | 48 loop ticks | 52 ticks over their period | 56 ticks skipped
///   60 worst lateness of a tick, µs | 64 worst work of a tick, µs | 68 worst replay steps in one tick (the
///   filter's) | 72 solution records dropped (the queue full) | 76 status records dropped
///   80 IMU silences (no sample for over 0.5 s: an unplug) | 84 the longest silence that ended, ms
///   the fixes refused by reason: 88 bad tag | 92 replayed | 96 bad length | 100 bad format | 104 implausible
///   108 capture time out of bounds | 112 rate limited | 116 fix-link frames the framing dropped (u32 from 16 on)
/// Version 1 was the first 88 bytes (no reasons); the decoder still reads it, the reasons then 0.
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::fixlink {

inline constexpr std::size_t kStatusRecordBytes = 120;
inline constexpr std::size_t kStatusRecordV1Bytes = 88;

struct StatusRecord {
  hal::TimeUs t_mono_us = 0;
  std::uint64_t samples = 0;
  std::uint64_t uart_rx_bytes = 0;
  std::uint64_t uart_rx_lost = 0;
  std::uint64_t mip_checksum_failures = 0;
  std::uint64_t mip_bytes_skipped = 0;
  std::uint64_t fixes_accepted = 0;
  std::uint64_t fixes_refused = 0;
  std::uint64_t fixes_applied = 0;
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped_ticks = 0;
  std::uint64_t worst_lateness_us = 0;
  std::uint64_t worst_work_us = 0;
  std::uint64_t worst_replay_steps = 0;
  std::uint64_t solutions_dropped = 0;
  std::uint64_t statuses_dropped = 0;
  std::uint64_t imu_silences = 0;
  std::uint64_t longest_silence_ms = 0;
  // The fix link's refusals by reason (fix_ingest.hpp's verdicts, grouped), and the frames its framing dropped.
  std::uint64_t refused_bad_tag = 0;        ///< Forged, or a bit flipped on the line.
  std::uint64_t refused_replayed = 0;       ///< A sequence number seen, or older than the window.
  std::uint64_t refused_bad_length = 0;
  std::uint64_t refused_bad_format = 0;     ///< Magic, version, flags, or a value the codec refuses.
  std::uint64_t refused_implausible = 0;
  std::uint64_t refused_out_of_bounds = 0;  ///< Capture time too old or ahead of its arrival.
  std::uint64_t refused_rate_limited = 0;
  std::uint64_t fix_frames_dropped = 0;     ///< Cut short or too long (COBS), never judged.
};

void encodeStatusRecord(const StatusRecord& r, std::span<std::uint8_t, kStatusRecordBytes> out);
/// False when the bytes are not a version-2 status record, nor a version-1 one of 88 bytes (length, magic,
/// version, reserved bytes, a time beyond ±2^52 µs).
bool decodeStatusRecord(std::span<const std::uint8_t> bytes, StatusRecord& out);

}  // namespace irbnav::drivers::fixlink
