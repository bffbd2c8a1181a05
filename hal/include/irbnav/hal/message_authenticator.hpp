#pragma once
/// @file
/// MessageAuthenticator: signs and verifies a message's authentication tag under a pre-shared key (the fix
/// link's datagrams, drivers/fixlink). The contract only: HMAC-SHA256, on the host over a Debian-packaged
/// library in platform/posix (hmac_sha256_authenticator.hpp), on the firmware the portable one in
/// drivers/fixlink (hmac_sha256.hpp, its key compiled in); the two give the same MAC (tested).
/// Tags are the first kTagBytes of the MAC. verify() compares in constant time. Never allocates.
/// The destructor is protected and non-virtual, as for ByteStream (hal/byte_stream.hpp): nothing deletes an
/// authenticator through this interface, and a virtual one would link the heap's operator delete into the
/// firmware.

#include <cstddef>
#include <cstdint>
#include <span>

namespace irbnav::hal {

class MessageAuthenticator {
 public:
  static constexpr std::size_t kTagBytes = 16;  ///< 128 bits of HMAC-SHA256 (RFC 2104 §5 truncation).

  /// Writes the tag of `message`.
  virtual void sign(std::span<const std::uint8_t> message, std::span<std::uint8_t, kTagBytes> tag) const = 0;
  /// True when `tag` is the tag of `message` (constant time in the tag's bytes).
  virtual bool verify(std::span<const std::uint8_t> message, std::span<const std::uint8_t, kTagBytes> tag) const = 0;

 protected:
  ~MessageAuthenticator() = default;
  MessageAuthenticator() = default;
  MessageAuthenticator(const MessageAuthenticator&) = default;
  MessageAuthenticator& operator=(const MessageAuthenticator&) = default;
};

}  // namespace irbnav::hal
