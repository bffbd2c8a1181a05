// COBS frames of the fix link on a serial line: cobs_frame_decoder.hpp.
#include "irbnav/drivers/fixlink/cobs_frame_decoder.hpp"

namespace irbnav::drivers::fixlink {

namespace {
constexpr std::uint8_t kFullBlock = 0xFF;  // a code of 0xFF: 254 data bytes and no zero after them
}  // namespace

// Cheshire and Baker §3: the payload is cut at each zero into blocks; a block is sent as its length + 1 (the
// code) and its non-zero bytes, the zero implied, except after a full block of 254 bytes (code 0xFF).
std::size_t encodeCobsFrame(std::span<const std::uint8_t> payload, std::span<std::uint8_t> out) {
  if (out.size() < cobsFrameBytes(payload.size())) return 0;
  std::size_t code_at = 0, w = 1;
  std::uint8_t code = 1;
  for (std::size_t i = 0; i < payload.size(); ++i) {
    const std::uint8_t b = payload[i];
    if (b != 0) {
      out[w++] = b;
      ++code;
    }
    // A full block is closed only when bytes follow it: the last block needs no code after it.
    if (b == 0 || (code == kFullBlock && i + 1 < payload.size())) {
      out[code_at] = code;
      code_at = w++;
      code = 1;
    }
  }
  out[code_at] = code;
  out[w++] = 0;
  return w;
}

void CobsFrameReader::append(std::uint8_t b, std::span<std::uint8_t> buf) {
  if (size_ == buf.size()) {
    overflow_ = true;
    return;
  }
  buf[size_++] = b;
}

FrameEvent CobsFrameReader::endFrame() {
  const bool empty = code_ == 0;
  const bool cut = remaining_ > 0;
  const bool overflow = overflow_;
  const std::size_t size = size_;
  size_ = 0;
  remaining_ = 0;
  code_ = 0;
  overflow_ = false;
  if (empty) return FrameEvent::kNone;  // idle zeros between frames
  if (cut) {
    ++counters_.malformed;
    return FrameEvent::kMalformed;
  }
  if (overflow) {
    ++counters_.oversize;
    return FrameEvent::kOversize;
  }
  ++counters_.frames;
  frame_size_ = size;
  return FrameEvent::kFrame;
}

FrameEvent CobsFrameReader::push(std::uint8_t byte, std::span<std::uint8_t> buf) {
  ++counters_.bytes;
  if (byte == 0) return endFrame();
  if (remaining_ > 0) {
    append(byte, buf);
    --remaining_;
    return FrameEvent::kNone;
  }
  if (code_ != 0 && code_ != kFullBlock) append(0, buf);  // the zero the previous block's code implied
  code_ = byte;
  remaining_ = static_cast<std::uint8_t>(byte - 1);
  return FrameEvent::kNone;
}

}  // namespace irbnav::drivers::fixlink
