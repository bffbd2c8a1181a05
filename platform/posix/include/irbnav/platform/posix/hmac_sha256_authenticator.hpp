#pragma once
/// @file
/// HmacSha256Authenticator: hal::MessageAuthenticator as HMAC-SHA256 (RFC 2104, FIPS 180-4) over nettle
/// (Debian's nettle-dev; no primitive is hand-written), the tag being the MAC's first 16 bytes. The key
/// comes from a key file (loadFixKeyFile) that only its owner may read. Verification compares in constant
/// time (nettle's memeql_sec). Never allocates after construction; const methods are thread-safe.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "irbnav/hal/message_authenticator.hpp"

namespace irbnav::platform::posix {

inline constexpr std::size_t kFixKeyMinBytes = 16;
inline constexpr std::size_t kFixKeyMaxBytes = 64;

/// A pre-shared key: 16-64 bytes.
struct FixKey {
  std::array<std::uint8_t, kFixKeyMaxBytes> bytes{};
  std::size_t size = 0;
};

/// Reads a key file: hex digits (32-128 of them: 16-64 bytes), optionally followed by a newline, e.g.
/// `openssl rand -hex 32 > fix.key && chmod 600 fix.key`. Refused, with the reason in `err`: a missing
/// or non-regular file, a file that its group or others may read or write (the permissions must be
/// 0600 or 0400), a file owned by another user, or anything but the hex key.
bool loadFixKeyFile(const std::string& path, FixKey& key, std::string& err);

class HmacSha256Authenticator final : public hal::MessageAuthenticator {
 public:
  /// Precondition: key.size in [kFixKeyMinBytes, kFixKeyMaxBytes].
  explicit HmacSha256Authenticator(const FixKey& key);
  ~HmacSha256Authenticator();
  HmacSha256Authenticator(const HmacSha256Authenticator&) = delete;
  HmacSha256Authenticator& operator=(const HmacSha256Authenticator&) = delete;

  void sign(std::span<const std::uint8_t> message, std::span<std::uint8_t, kTagBytes> tag) const override;
  bool verify(std::span<const std::uint8_t> message, std::span<const std::uint8_t, kTagBytes> tag) const override;

  /// The whole 32-byte MAC (for the RFC 4231 test vectors).
  void mac(std::span<const std::uint8_t> message, std::span<std::uint8_t, 32> out) const;

 private:
  struct Keyed;                       // nettle's keyed context, kept out of this header
  alignas(16) std::array<std::uint8_t, 512> keyed_{};  // storage for Keyed (checked by static_assert)
};

}  // namespace irbnav::platform::posix
