#pragma once
/// @file
/// Big-endian reading and writing of MIP values (docs/mip-protocol.md §1; DCP p. 14): every
/// multi-byte value on the wire is big-endian; floats are IEEE-754 single, doubles IEEE-754 double.
///
/// BeReader walks a span and turns sticky-false on the first read past its end (then yields zeros), so a
/// decoder reads a whole layout and checks ok() once. BeWriter appends to a caller-owned span the same way.
/// Neither owns memory, allocates, or throws.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace irbnav::drivers::gx3 {

class BeReader {
 public:
  explicit BeReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  std::uint8_t u8() { return take(1) ? bytes_[pos_ - 1] : 0; }
  std::uint16_t u16() { return big<std::uint16_t>(); }
  std::int16_t s16() { return static_cast<std::int16_t>(u16()); }  // two's complement (C++20)
  std::uint32_t u32() { return big<std::uint32_t>(); }
  float f32() {
    const std::uint32_t bits = u32();
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
  }
  double f64() {
    const std::uint64_t bits = big<std::uint64_t>();
    double d;
    std::memcpy(&d, &bits, sizeof d);
    return d;
  }
  /// Copies n raw bytes (strings); zeros past the end.
  void raw(std::span<std::uint8_t> out) {
    if (!take(out.size())) {
      std::memset(out.data(), 0, out.size());
      return;
    }
    std::memcpy(out.data(), bytes_.data() + pos_ - out.size(), out.size());
  }

  bool ok() const { return ok_; }
  std::size_t remaining() const { return ok_ ? bytes_.size() - pos_ : 0; }

 private:
  bool take(std::size_t n) {
    if (!ok_ || bytes_.size() - pos_ < n) {
      ok_ = false;
      return false;
    }
    pos_ += n;
    return true;
  }
  // The next sizeof(T) bytes as a big-endian unsigned integer (0 past the end): one load and, on a
  // little-endian target, one byte swap (GCC's and Clang's builtins; the board and the hosts are little-endian).
  template <typename T>
  T big() {
    if (!take(sizeof(T))) return 0;
    T v;
    std::memcpy(&v, bytes_.data() + pos_ - sizeof(T), sizeof(T));
    if constexpr (__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__) {
      if constexpr (sizeof(T) == 2) v = __builtin_bswap16(v);
      if constexpr (sizeof(T) == 4) v = __builtin_bswap32(v);
      if constexpr (sizeof(T) == 8) v = __builtin_bswap64(v);
    }
    return v;
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

class BeWriter {
 public:
  explicit BeWriter(std::span<std::uint8_t> dst) : dst_(dst) {}

  void u8(std::uint8_t v) { uint(v, 1); }
  void u16(std::uint16_t v) { uint(v, 2); }
  void s16(std::int16_t v) { uint(static_cast<std::uint16_t>(v), 2); }
  void u32(std::uint32_t v) { uint(v, 4); }
  void f32(float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    uint(bits, 4);
  }
  void f64(double d) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    uint(bits, 8);
  }
  void raw(std::span<const std::uint8_t> src) {
    if (!ok_ || dst_.size() - pos_ < src.size()) {
      ok_ = false;
      return;
    }
    std::memcpy(dst_.data() + pos_, src.data(), src.size());
    pos_ += src.size();
  }

  bool ok() const { return ok_; }
  std::size_t size() const { return pos_; }

 private:
  void uint(std::uint64_t v, std::size_t n) {
    if (!ok_ || dst_.size() - pos_ < n) {
      ok_ = false;
      return;
    }
    for (std::size_t i = 0; i < n; ++i) dst_[pos_ + i] = static_cast<std::uint8_t>(v >> (8 * (n - 1 - i)));
    pos_ += n;
  }

  std::span<std::uint8_t> dst_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace irbnav::drivers::gx3
