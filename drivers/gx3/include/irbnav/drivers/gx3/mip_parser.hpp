#pragma once
/// @file
/// MIP packet framing for the 3DM-GX3-35 (docs/mip-protocol.md §1; DCP pp. 11-14, 23, 94-95).
///
/// A packet is `75 65 <set> <L> <L payload bytes> <A> <B>`: the payload is a run of fields
/// `[len][descriptor][len-2 bytes]` whose lengths add up to L, and A, B are a Fletcher checksum over every
/// byte from the first sync byte to the last payload byte. At most 4 + 255 + 2 = 261 bytes.
/// MipParser is fed any chunks (down to one byte), keeps one packet in a fixed 261-byte buffer, and hands
/// each valid packet to a sink. On a checksum failure, a timeout of a partial packet, or field lengths that
/// do not add up, it resynchronises at the byte after the failed sync (a "ghost" 75 65 inside data must not
/// swallow the real packets behind it, §5.3). Every discarded byte is counted; nothing is accepted that
/// failed a check. Time: each packet carries the receive time of the chunk holding its first byte.
/// Never allocates, never blocks; single-threaded.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::gx3 {

inline constexpr std::uint8_t kMipSync1 = 0x75;  ///< 'u'
inline constexpr std::uint8_t kMipSync2 = 0x65;  ///< 'e'
inline constexpr std::size_t kMipHeaderSize = 4;
inline constexpr std::size_t kMipChecksumSize = 2;
inline constexpr std::size_t kMipMaxPacketSize = kMipHeaderSize + 255 + kMipChecksumSize;  ///< 261 (DCP p. 99)

/// The Fletcher checksum of MIP (DCP p. 95): A += byte, B += A (mod 256) over `bytes`; returns (A << 8) | B.
std::uint16_t mipChecksum(std::span<const std::uint8_t> bytes);

/// One valid packet, viewed in the parser's buffer or the chunk fed: valid only during the sink call.
struct MipPacketView {
  std::uint8_t descriptor_set = 0;
  std::span<const std::uint8_t> payload{};  ///< The L payload bytes (fields).
  std::span<const std::uint8_t> bytes{};    ///< The whole packet, sync to checksum.
  hal::TimeUs t_rx_us = hal::kTimeUnknownUs;  ///< Receive time of the chunk holding the first sync byte.
};

/// One field of a payload: `[len][descriptor][data]`.
struct MipField {
  std::uint8_t descriptor = 0;
  std::span<const std::uint8_t> data{};  ///< len - 2 bytes.
};

/// Walks the fields of a payload whose lengths were validated by the parser.
class MipFieldIterator {
 public:
  explicit MipFieldIterator(std::span<const std::uint8_t> payload) : payload_(payload) {}
  /// The next field; false at the end. Inline: the decoders walk every field of every packet.
  bool next(MipField& out) {
    if (pos_ + 2 > payload_.size()) return false;
    const std::size_t len = payload_[pos_];
    if (len < 2 || pos_ + len > payload_.size()) return false;
    out.descriptor = payload_[pos_ + 1];
    out.data = payload_.subspan(pos_ + 2, len - 2);
    pos_ += len;
    return true;
  }

 private:
  std::span<const std::uint8_t> payload_;
  std::size_t pos_ = 0;
};

/// True when the field lengths of `payload` are each ≥ 2 and add up to its size exactly.
bool mipFieldLengthsValid(std::span<const std::uint8_t> payload);

struct MipParserCounters {
  std::uint64_t packets = 0;            ///< Valid packets handed to the sink.
  std::uint64_t checksum_failures = 0;
  std::uint64_t bad_field_lengths = 0;  ///< Checksum right, fields not adding up to L: rejected.
  std::uint64_t timeouts = 0;           ///< Partial packets abandoned after the packet timeout.
  std::uint64_t resyncs = 0;            ///< Restarts of the search at the byte after a failed sync.
  std::uint64_t bytes_skipped = 0;      ///< Bytes that ended up in no valid packet.
  std::uint64_t truncated = 0;          ///< Partial packets left when the stream ended (finish()).
};

/// SDK2's packet timeout for a baud rate: 261 × 10 bits × 1.5 / baud, in µs (34 ms at 115200).
constexpr hal::DurationUs mipPacketTimeoutUs(std::uint32_t baud) {
  return static_cast<hal::DurationUs>(261ull * 10ull * 1500ull * 1000ull / baud);
}

class MipParser {
 public:
  explicit MipParser(hal::DurationUs packet_timeout_us = mipPacketTimeoutUs(115200))
      : timeout_us_(packet_timeout_us) {}

  /// Feeds a chunk that arrived at t_rx_us. `sink(const MipPacketView&)` is called for each valid packet.
  template <typename Sink>
  void feed(std::span<const std::uint8_t> chunk, hal::TimeUs t_rx_us, Sink&& sink);

  /// Abandons a partial packet older than the timeout (call when no bytes come).
  template <typename Sink>
  void checkTimeout(hal::TimeUs now_us, Sink&& sink);

  /// The stream has ended (end of a file, a closed port): a partial packet is counted as truncated and its
  /// bytes rescanned, so a complete packet behind a ghost sync is still delivered. The parser is then empty.
  template <typename Sink>
  void finish(Sink&& sink);

  /// A new partial-packet timeout (after a baud change); buffered bytes and counters are kept.
  void setTimeout(hal::DurationUs packet_timeout_us) { timeout_us_ = packet_timeout_us; }

  const MipParserCounters& counters() const { return counters_; }
  std::size_t buffered() const { return len_; }

 private:
  // Appends one byte; returns true when buf_[0..len_) is a complete packet candidate.
  bool push(std::uint8_t b, hal::TimeUs t_rx_us);
  std::size_t expectedLength() const { return kMipHeaderSize + buf_[3] + kMipChecksumSize; }
  // Validates the complete candidate; true if it is a packet (the sink is then called by the caller).
  bool validate() { return validatePacket(buf_.data(), len_); }
  // The checksum and the field lengths of the `len` bytes at `packet` (sync to checksum), counted on failure.
  bool validatePacket(const std::uint8_t* packet, std::size_t len);
  // Drops the candidate's first byte and re-scans the rest (resync at the byte after the sync).
  template <typename Sink>
  void resync(Sink&& sink);
  template <typename Sink>
  void scan(std::size_t from, Sink&& sink);
  // Hands the validated candidate to the sink and empties the buffer.
  template <typename Sink>
  void deliver(Sink&& sink);

  hal::DurationUs timeout_us_;
  std::array<std::uint8_t, kMipMaxPacketSize> buf_{};
  std::array<hal::TimeUs, kMipMaxPacketSize> t_rx_{};
  std::size_t len_ = 0;
  MipParserCounters counters_{};
};

template <typename Sink>
void MipParser::feed(std::span<const std::uint8_t> chunk, hal::TimeUs t_rx_us, Sink&& sink) {
  // The same byte-by-byte state machine as push(), with the common case taken in bulk: with nothing buffered,
  // the next sync is searched with memchr and a packet lying whole in the chunk is validated and delivered
  // in place, never copied. Only a candidate begun in an earlier chunk (or cut by this chunk's end) goes
  // through the buffer, byte by byte. The counters, the packets and their times are those of the byte-by-byte
  // machine: every chunking gives the same (mip_parser_test).
  const std::uint8_t* const p = chunk.data();
  const std::size_t n = chunk.size();
  std::size_t i = 0;
  while (i < n) {
    if (len_ > 0) {  // a candidate from an earlier chunk, the timeout checked before each byte
      while (len_ > 0 && t_rx_us - t_rx_[0] > timeout_us_) {
        ++counters_.timeouts;
        resync(sink);
      }
      if (len_ >= kMipHeaderSize) {
        // Its length known: the rest of it at once (nothing in it is checked before it is complete, and the
        // timeout's condition cannot change within a chunk).
        const std::size_t take = std::min(expectedLength() - len_, n - i);
        std::memcpy(buf_.data() + len_, p + i, take);
        std::fill_n(t_rx_.data() + len_, take, t_rx_us);
        len_ += take;
        i += take;
        if (len_ < expectedLength()) return;
      } else if (!push(p[i++], t_rx_us)) {
        continue;
      }
      if (validate()) {
        deliver(sink);
      } else {
        resync(sink);
      }
      continue;
    }
    const void* sync = std::memchr(p + i, kMipSync1, n - i);
    if (sync == nullptr) {
      counters_.bytes_skipped += n - i;
      return;
    }
    const auto k = static_cast<std::size_t>(static_cast<const std::uint8_t*>(sync) - p);
    counters_.bytes_skipped += k - i;
    i = k;
    if (i + 1 < n && p[i + 1] != kMipSync2) {  // a 0x75 that is no sync: skipped, the next byte looked at again
      ++counters_.bytes_skipped;
      ++i;
      continue;
    }
    const std::size_t total = i + kMipHeaderSize <= n ? kMipHeaderSize + p[i + 3] + kMipChecksumSize : n + 1;
    if (i + total > n) {  // cut by the chunk's end: buffered (push checks nothing past the sync pair)
      for (; i < n; ++i, ++len_) {
        buf_[len_] = p[i];
        t_rx_[len_] = t_rx_us;
      }
      return;
    }
    if (validatePacket(p + i, total)) {
      ++counters_.packets;
      sink(MipPacketView{p[i + 2], std::span<const std::uint8_t>(p + i + kMipHeaderSize, p[i + 3]),
                         std::span<const std::uint8_t>(p + i, total), t_rx_us});
      i += total;
    } else {  // resync at the byte after the failed sync, as resync() does with a buffered candidate
      ++counters_.resyncs;
      ++counters_.bytes_skipped;
      ++i;
    }
  }
}

template <typename Sink>
void MipParser::deliver(Sink&& sink) {
  ++counters_.packets;
  sink(MipPacketView{buf_[2], std::span<const std::uint8_t>(buf_.data() + kMipHeaderSize, buf_[3]),
                     std::span<const std::uint8_t>(buf_.data(), len_), t_rx_[0]});
  len_ = 0;
}

template <typename Sink>
void MipParser::checkTimeout(hal::TimeUs now_us, Sink&& sink) {
  while (len_ > 0 && now_us - t_rx_[0] > timeout_us_) {
    ++counters_.timeouts;
    resync(sink);
  }
}

template <typename Sink>
void MipParser::finish(Sink&& sink) {
  if (len_ > 0) ++counters_.truncated;
  while (len_ > 0) resync(sink);
}

template <typename Sink>
void MipParser::resync(Sink&& sink) {
  ++counters_.resyncs;
  ++counters_.bytes_skipped;  // the failed sync byte
  scan(1, sink);
}

template <typename Sink>
void MipParser::scan(std::size_t from, Sink&& sink) {
  // Re-feed the buffered bytes after `from` through the state machine, in order. Bounded by 261 bytes per
  // failure; a packet found inside is delivered, a further failure resyncs again (iteratively).
  std::array<std::uint8_t, kMipMaxPacketSize> bytes{};
  std::array<hal::TimeUs, kMipMaxPacketSize> times{};
  std::size_t n = 0;
  for (std::size_t i = from; i < len_; ++i, ++n) {
    bytes[n] = buf_[i];
    times[n] = t_rx_[i];
  }
  len_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (push(bytes[i], times[i])) {
      if (validate()) {
        deliver(sink);
      } else {
        // Drop this candidate's sync and rescan what is left of it plus the rest of `bytes`.
        ++counters_.resyncs;
        ++counters_.bytes_skipped;
        std::array<std::uint8_t, kMipMaxPacketSize> rest{};
        std::array<hal::TimeUs, kMipMaxPacketSize> rest_t{};
        std::size_t m = 0;
        for (std::size_t k = 1; k < len_; ++k, ++m) {
          rest[m] = buf_[k];
          rest_t[m] = t_rx_[k];
        }
        for (std::size_t k = i + 1; k < n && m < kMipMaxPacketSize; ++k, ++m) {
          rest[m] = bytes[k];
          rest_t[m] = times[k];
        }
        len_ = 0;
        bytes = rest;
        times = rest_t;
        n = m;
        i = static_cast<std::size_t>(-1);  // restart the loop at 0
      }
    }
  }
}

}  // namespace irbnav::drivers::gx3
