#pragma once
/// @file
/// SerialFixLink: the fix link's receiver on a serial line (docs/formats.md, "Fix frames on a serial line"):
/// the line's bytes into COBS frames (cobs_frame_decoder.hpp), each frame through the admission policy
/// (fix_ingest.hpp: length, tag, replay window, capture-time bound, plausibility, rate). A frame is
/// judged when its closing 0x00 arrives, at that byte's arrival time; bytes the framing drops (frames too long
/// or cut short) are counted by the decoder, every frame the admission refuses by its verdict.
/// Time: int64 µs on the caller's local clock (the board's monotonic clock). Never allocates, never throws,
/// never reads a clock. Single-threaded: the main loop, fed from the UART's receive ring.

#include <cstdint>

#include "irbnav/drivers/fixlink/cobs_frame_decoder.hpp"
#include "irbnav/drivers/fixlink/fix_ingest.hpp"
#include "irbnav/hal/absolute_fix.hpp"
#include "irbnav/hal/message_authenticator.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::fixlink {

class SerialFixLink {
 public:
  SerialFixLink(const hal::MessageAuthenticator& auth, const FixIngestConfig& config) : ingest_(auth, config) {}

  /// One byte of the line, arrived at t_rx_us. True when it closed a frame whose datagram was accepted: `out`
  /// then holds the fix (its times on the local clock), and is not written otherwise.
  bool onByte(std::uint8_t byte, hal::TimeUs t_rx_us, hal::AbsoluteFix& out) {
    if (decoder_.push(byte) != FrameEvent::kFrame) return false;
    return ingest_.onDatagram(decoder_.frame(), t_rx_us, out) == IngestVerdict::kAccepted;
  }

  const FrameCounters& frames() const { return decoder_.counters(); }
  const FixIngest& ingest() const { return ingest_; }

 private:
  CobsFrameDecoder decoder_;
  FixIngest ingest_;
};

}  // namespace irbnav::drivers::fixlink
