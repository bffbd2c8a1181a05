#pragma once
/// @file
/// ByteStream: a bidirectional byte link (UART, USB virtual COM port, a replayed capture, a test fake).
///
/// Ownership: the caller owns the buffers; an implementation never keeps a pointer past the call.
/// Time: read() reports t_rx_us, the host time at which the first returned byte arrived (or the best
/// bound the platform has), on the monotonic time base (hal/time.hpp).
/// Implementations in platform/ may block for at most timeout_us; a test fake never blocks.
/// The destructor is protected and non-virtual: instances are static or owned by their composition root,
/// never deleted through this interface (so no deleting destructor pulls operator delete into firmware).

#include <cstddef>
#include <cstdint>
#include <span>

#include "irbnav/hal/status.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::hal {

struct ReadResult {
  std::size_t count = 0;             ///< Bytes written to the destination (0 on timeout).
  TimeUs t_rx_us = kTimeUnknownUs;   ///< Arrival time of the first of those bytes.
  Status status = Status::kOk;       ///< kOk, kTimeout, kDisconnected or kIoError.
};

class ByteStream {
 public:
  /// Reads up to dst.size() bytes, waiting at most timeout_us for the first one.
  virtual ReadResult read(std::span<std::uint8_t> dst, DurationUs timeout_us) = 0;
  /// Writes all of src or fails; returns kOk, kTimeout, kDisconnected or kIoError.
  virtual Status write(std::span<const std::uint8_t> src) = 0;

 protected:
  ByteStream() = default;
  ByteStream(const ByteStream&) = default;
  ByteStream& operator=(const ByteStream&) = default;
  ~ByteStream() = default;
};

}  // namespace irbnav::hal
