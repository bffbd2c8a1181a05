#include "irbnav/drivers/gx3/mip_parser.hpp"

namespace irbnav::drivers::gx3 {

std::uint16_t mipChecksum(std::span<const std::uint8_t> bytes) {
  std::uint8_t a = 0;
  std::uint8_t b = 0;
  for (std::uint8_t x : bytes) {
    a = static_cast<std::uint8_t>(a + x);
    b = static_cast<std::uint8_t>(b + a);
  }
  return static_cast<std::uint16_t>((a << 8) | b);
}

bool MipFieldIterator::next(MipField& out) {
  if (pos_ + 2 > payload_.size()) return false;
  const std::size_t len = payload_[pos_];
  if (len < 2 || pos_ + len > payload_.size()) return false;
  out.descriptor = payload_[pos_ + 1];
  out.data = payload_.subspan(pos_ + 2, len - 2);
  pos_ += len;
  return true;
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

bool MipParser::validate() {
  const std::size_t body = len_ - kMipChecksumSize;
  const std::uint16_t sum = mipChecksum(std::span<const std::uint8_t>(buf_.data(), body));
  const auto wire = static_cast<std::uint16_t>((buf_[body] << 8) | buf_[body + 1]);
  if (sum != wire) {
    ++counters_.checksum_failures;
    return false;
  }
  if (!mipFieldLengthsValid(std::span<const std::uint8_t>(buf_.data() + kMipHeaderSize, buf_[3]))) {
    ++counters_.bad_field_lengths;
    return false;
  }
  return true;
}

}  // namespace irbnav::drivers::gx3
