#pragma once
/// @file
/// The two capture formats of irbnav (docs/formats.md, "Captures"):
///  - raw: exactly the bytes a port gave, nothing else (what MIP Monitor or `cat /dev/ttyACM0 > f.bin` record);
///  - timestamped (`.irbcap`): a header, then records of bytes received, bytes sent and link events, each with
///    the host's monotonic receive/send time in µs, so a replay reproduces the live timing and the commands.
///
/// Timestamped layout, little-endian:
///   magic "IRBNAVC1" (8 bytes) | u32 header length H | H bytes of UTF-8 "key=value\n" lines
///   then records: u8 kind | u8 status | u16 reserved (0) | u32 length N | i64 t_us | N bytes
/// kind 1 = received, 2 = sent, 3 = event (status = hal::Status, the bytes a UTF-8 note). N ≤ 1 MiB.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "irbnav/hal/status.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::platform::replay {

inline constexpr char kCaptureMagic[8] = {'I', 'R', 'B', 'N', 'A', 'V', 'C', '1'};
inline constexpr std::size_t kCaptureRecordHeaderSize = 16;
inline constexpr std::uint32_t kCaptureMaxRecordBytes = 1u << 20;
inline constexpr std::uint32_t kCaptureMaxHeaderBytes = 1u << 16;

enum class RecordKind : std::uint8_t { kReceived = 1, kSent = 2, kEvent = 3 };

struct CaptureRecord {
  RecordKind kind = RecordKind::kReceived;
  hal::Status status = hal::Status::kOk;  ///< kEvent: what happened (kDisconnected, kOk = reconnected, ...).
  hal::TimeUs t_us = hal::kTimeUnknownUs;  ///< Host monotonic time of arrival (received) or of the write (sent).
  std::vector<std::uint8_t> bytes;
};

enum class CaptureFormat : std::uint8_t { kRaw, kTimestamped };

/// kTimestamped if the bytes start with the magic, else kRaw (the readers detect on their input's own buffered
/// prefix, so a pipe is read once).
CaptureFormat captureFormatOf(std::span<const std::uint8_t> prefix);

}  // namespace irbnav::platform::replay
