#pragma once
/// @file
/// The fix link over a serial line (docs/formats.md, "Fix frames on a serial line"): each 96-byte fix
/// datagram (fix_datagram.hpp) is sent COBS-encoded (Consistent Overhead Byte Stuffing: Cheshire and Baker,
/// IEEE/ACM Trans. Networking 7(2), 1999) and followed by one 0x00, which no encoded byte equals: a receiver
/// that starts mid-frame or loses bytes is in step again at the next 0x00. 96 bytes encode to 97, so a frame
/// is 98 bytes on the line. The datagram's own length and tag checks (FixIngest) then judge what a frame holds.
///
/// CobsFrameDecoder takes the line's bytes one at a time and returns, at each 0x00, whether a frame of at most
/// kMaxFrameBytes decoded bytes ended (kFrame: frame() holds it until the next push), or what was wrong with
/// it: longer than kMaxFrameBytes (kOversize: the rest up to the 0x00 is dropped), or a code byte that promised
/// more bytes than came before the 0x00 (kMalformed: a byte lost on the line). Zeros in a row are idle, not
/// frames. Every outcome is counted. Never allocates, never throws; state kMaxFrameBytes + 24 bytes.
/// BasicCobsFrameDecoder<N> is the same decoder for frames of up to N bytes: the firmware's solution stream on
/// UART2 uses the same framing (docs/formats.md, "The solution stream on a serial line"), read by the host.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbnav/drivers/fixlink/fix_datagram.hpp"

namespace irbnav::drivers::fixlink {

inline constexpr std::size_t kMaxFrameBytes = kFixDatagramBytes;
/// Bytes on the line for a payload of n bytes: one code byte per 254 data bytes (at least one), the 0x00.
constexpr std::size_t cobsFrameBytes(std::size_t n) { return n + n / 254 + 1 + 1; }
inline constexpr std::size_t kFixFrameBytes = cobsFrameBytes(kFixDatagramBytes);

/// Writes `payload` COBS-encoded and its closing 0x00 into `out`; returns the bytes written, or 0 when `out`
/// is shorter than cobsFrameBytes(payload.size()).
std::size_t encodeCobsFrame(std::span<const std::uint8_t> payload, std::span<std::uint8_t> out);

enum class FrameEvent : std::uint8_t { kNone, kFrame, kOversize, kMalformed };

struct FrameCounters {
  std::uint64_t bytes = 0;      ///< Every byte pushed.
  std::uint64_t frames = 0;     ///< kFrame.
  std::uint64_t oversize = 0;   ///< kOversize.
  std::uint64_t malformed = 0;  ///< kMalformed.
};

/// The decoding state machine over a buffer its owner keeps (BasicCobsFrameDecoder below owns one).
class CobsFrameReader {
 public:
  /// One byte of the line; `buf` is the same buffer at every call (its size: the longest frame accepted).
  FrameEvent push(std::uint8_t byte, std::span<std::uint8_t> buf);
  std::size_t frameSize() const { return frame_size_; }
  const FrameCounters& counters() const { return counters_; }

 private:
  FrameEvent endFrame();
  void append(std::uint8_t b, std::span<std::uint8_t> buf);

  std::size_t size_ = 0;        ///< Decoded bytes of the frame being received.
  std::size_t frame_size_ = 0;  ///< Of the last complete frame.
  std::uint8_t remaining_ = 0;  ///< Data bytes still due in the current block (0: the next byte is a code).
  std::uint8_t code_ = 0;       ///< The current block's code (0: no block yet in this frame).
  bool overflow_ = false;
  FrameCounters counters_;
};

/// A decoder of frames of at most N decoded bytes (the fix link's: a datagram's 96; a solution stream's
/// listener: its longest record).
template <std::size_t N>
class BasicCobsFrameDecoder {
 public:
  static constexpr std::size_t kMaxBytes = N;
  FrameEvent push(std::uint8_t byte) { return reader_.push(byte, buf_); }
  /// The last kFrame's decoded bytes (valid until the next push).
  std::span<const std::uint8_t> frame() const { return {buf_.data(), reader_.frameSize()}; }
  const FrameCounters& counters() const { return reader_.counters(); }

 private:
  std::array<std::uint8_t, N> buf_{};
  CobsFrameReader reader_;
};

using CobsFrameDecoder = BasicCobsFrameDecoder<kMaxFrameBytes>;

}  // namespace irbnav::drivers::fixlink
