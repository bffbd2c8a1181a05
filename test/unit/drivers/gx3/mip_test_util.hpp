#pragma once
// Helpers for the GX3-35 driver tests: golden vectors written as docs/mip-protocol.md §8.2 writes them ("75 65 01 ..."),
// packet views of byte vectors, and framing a stream into packets.
#include <cstdint>
#include <cstdlib>
#include <span>
#include <string>
#include <vector>

#include "irbnav/drivers/gx3/mip_packet_builder.hpp"
#include "irbnav/drivers/gx3/mip_parser.hpp"

namespace irbnav::test {

using Bytes = std::vector<std::uint8_t>;

/// "75 65 01 02" → bytes; spaces optional; aborts on a bad digit (a typo in a test vector).
inline Bytes hex(const char* text) {
  Bytes out;
  int nibble = -1;
  for (const char* c = text; *c != '\0'; ++c) {
    int v;
    if (*c >= '0' && *c <= '9') v = *c - '0';
    else if (*c >= 'A' && *c <= 'F') v = *c - 'A' + 10;
    else if (*c >= 'a' && *c <= 'f') v = *c - 'a' + 10;
    else if (*c == ' ') continue;
    else std::abort();
    if (nibble < 0) {
      nibble = v;
    } else {
      out.push_back(static_cast<std::uint8_t>(nibble * 16 + v));
      nibble = -1;
    }
  }
  if (nibble >= 0) std::abort();
  return out;
}

inline Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

/// A view of one complete packet held in `b` (no checks: the tests frame first where it matters).
inline drivers::gx3::MipPacketView view(const Bytes& b, hal::TimeUs t_rx_us = 0) {
  return drivers::gx3::MipPacketView{b[2], std::span<const std::uint8_t>(b.data() + 4, b[3]),
                                     std::span<const std::uint8_t>(b), t_rx_us};
}

inline Bytes toBytes(const drivers::gx3::MipPacket& p) { return Bytes(p.bytes().begin(), p.bytes().end()); }

/// The packets the parser finds in a stream fed in one chunk.
inline std::vector<Bytes> framed(const Bytes& stream) {
  drivers::gx3::MipParser parser;
  std::vector<Bytes> out;
  auto sink = [&](const drivers::gx3::MipPacketView& p) { out.emplace_back(p.bytes.begin(), p.bytes.end()); };
  parser.feed(std::span<const std::uint8_t>(stream), 0, sink);
  parser.finish(sink);
  return out;
}

/// "75 65 01 02 ..." of a byte vector, for failure messages.
inline std::string toHex(const Bytes& b) {
  static const char* kDigits = "0123456789ABCDEF";
  std::string s;
  for (std::uint8_t x : b) {
    if (!s.empty()) s += ' ';
    s += kDigits[x >> 4];
    s += kDigits[x & 15];
  }
  return s;
}

}  // namespace irbnav::test
