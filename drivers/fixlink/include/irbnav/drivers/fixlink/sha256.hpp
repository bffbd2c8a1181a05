#pragma once
/// @file
/// Sha256: the SHA-256 hash (FIPS 180-4 §6.2), portable C++ for the firmware, which has no crypto library
/// (the host's fix link uses nettle: platform/posix/hmac_sha256_authenticator.hpp; the two are checked
/// against each other in the platform tests). Streaming: update() any number of times, then finish().
/// Big-endian words and length as the standard says (§5.1.1, §6.2.2), whatever the CPU's byte order.
/// No table but the 64 round constants (§4.2.2, in flash); state 108 bytes. Never allocates, never throws.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace irbnav::drivers::fixlink {

class Sha256 {
 public:
  static constexpr std::size_t kDigestBytes = 32;
  static constexpr std::size_t kBlockBytes = 64;

  Sha256() { reset(); }
  /// Back to the initial hash value H(0) (§5.3.3), nothing hashed.
  void reset();
  void update(std::span<const std::uint8_t> data);
  /// Pads (§5.1.1), writes the digest and leaves the object to be reset() before its next use.
  void finish(std::span<std::uint8_t, kDigestBytes> digest);

 private:
  void compress(const std::uint8_t* block);

  std::array<std::uint32_t, 8> h_{};
  std::array<std::uint8_t, kBlockBytes> block_{};
  std::uint64_t length_bytes_ = 0;  ///< Bytes hashed so far (the message length of §5.1.1, in bytes).
  std::size_t fill_ = 0;            ///< Bytes waiting in block_.
};

}  // namespace irbnav::drivers::fixlink
