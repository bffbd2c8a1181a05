#include "irbnav/drivers/gx3/mip_parser.hpp"

#include <algorithm>
#include <cstring>

namespace irbnav::drivers::gx3 {

std::uint16_t mipChecksum(std::span<const std::uint8_t> bytes) {
  // The sums modulo 256 at the end: 32-bit sums cannot overflow before, a ≤ 255 n and b ≤ 255 n (n + 1) / 2 for
  // any n < 5,800 bytes, and a packet has at most 261; longer input is reduced every 4,096 bytes.
  std::uint32_t a = 0;
  std::uint32_t b = 0;
  std::size_t i = 0;
  while (i < bytes.size()) {
    const std::size_t end = std::min(bytes.size(), i + 4096);
    if constexpr (__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__) {  // GCC's and Clang's predefined byte order
      // Eight steps of a += x, b += a at once: a += S and b += 8 a + W, S = Σ x_j and W = Σ (8 − j) x_j over
      // the bytes x_0 ... x_7 of one 64-bit load, summed in its four 16-bit lanes (byte j in bits 8j):
      // e = x_0, x_2, x_4, x_6 and o = x_1, x_3, x_5, x_7, so W = Σ_k (7 − 2k)(e_k + o_k) + Σ_k e_k. A lane's
      // horizontal sum, weighted or not, is the top lane of a product with 1 or (7, 5, 3, 1) in its lanes
      // (no lane of a product exceeds 16 bits: 510 × 16).
      constexpr std::uint64_t kLow = 0x00FF00FF00FF00FFull, kOnes = 0x0001000100010001ull;
      constexpr std::uint64_t kWeights = 0x0007000500030001ull;  // lane j holds 2j + 1: the top lane gets 7 e_0 ...
      for (; i + 8 <= end; i += 8) {
        std::uint64_t w = 0;
        std::memcpy(&w, bytes.data() + i, 8);
        const std::uint64_t e = w & kLow;
        const std::uint64_t pairs = e + ((w >> 8) & kLow);
        const auto sum = static_cast<std::uint32_t>((pairs * kOnes) >> 48);
        const auto weighted = static_cast<std::uint32_t>(((pairs * kWeights) >> 48) + ((e * kOnes) >> 48));
        b += 8u * a + weighted;
        a += sum;
      }
    }
    for (; i < end; ++i) {
      a += bytes[i];
      b += a;
    }
    a &= 0xFFu;
    b &= 0xFFu;
  }
  return static_cast<std::uint16_t>(((a & 0xFFu) << 8) | (b & 0xFFu));
}

bool mipFieldLengthsValid(std::span<const std::uint8_t> payload) {
  std::size_t pos = 0;
  while (pos < payload.size()) {
    const std::size_t len = payload[pos];
    if (len < 2 || pos + len > payload.size()) return false;
    pos += len;
  }
  return pos == payload.size();
}

bool MipParser::push(std::uint8_t b, hal::TimeUs t_rx_us) {
  for (;;) {
    if (len_ == 0) {
      if (b != kMipSync1) {
        ++counters_.bytes_skipped;
        return false;
      }
    } else if (len_ == 1 && b != kMipSync2) {
      // The 0x75 was not a sync: skip it and look at b again as a possible first sync byte.
      ++counters_.bytes_skipped;
      len_ = 0;
      continue;
    }
    buf_[len_] = b;
    t_rx_[len_] = t_rx_us;
    ++len_;
    return len_ >= kMipHeaderSize && len_ == expectedLength();
  }
}

bool MipParser::validatePacket(const std::uint8_t* packet, std::size_t len) {
  const std::size_t body = len - kMipChecksumSize;
  const std::uint16_t sum = mipChecksum(std::span<const std::uint8_t>(packet, body));
  const auto wire = static_cast<std::uint16_t>((packet[body] << 8) | packet[body + 1]);
  if (sum != wire) {
    ++counters_.checksum_failures;
    return false;
  }
  if (!mipFieldLengthsValid(std::span<const std::uint8_t>(packet + kMipHeaderSize, packet[3]))) {
    ++counters_.bad_field_lengths;
    return false;
  }
  return true;
}

}  // namespace irbnav::drivers::gx3
