#pragma once
/// @file
/// HmacSha256: hal::MessageAuthenticator as HMAC-SHA256 (RFC 2104 §2 over FIPS 180-4's SHA-256, sha256.hpp),
/// portable, for the firmware's fix link; the host's is the same function over nettle
/// (platform/posix/hmac_sha256_authenticator.hpp), and the platform tests check that both give the same MAC.
/// The tag is the MAC's first kTagBytes (RFC 2104 §5). A key longer than a block (64 bytes) is hashed first
/// (§2); the object keeps only the two hash states after the padded key (K ⊕ ipad, K ⊕ opad), not the key.
/// verify() compares every tag byte whatever the first difference (constant time in the tag).
/// Never allocates, never throws; const methods are reentrant (each MAC works on copies of the states).

#include <cstddef>
#include <cstdint>
#include <span>

#include "irbnav/drivers/fixlink/sha256.hpp"
#include "irbnav/hal/message_authenticator.hpp"

namespace irbnav::drivers::fixlink {

class HmacSha256 final : public hal::MessageAuthenticator {
 public:
  static constexpr std::size_t kMacBytes = Sha256::kDigestBytes;

  explicit HmacSha256(std::span<const std::uint8_t> key);

  void sign(std::span<const std::uint8_t> message, std::span<std::uint8_t, kTagBytes> tag) const override;
  bool verify(std::span<const std::uint8_t> message, std::span<const std::uint8_t, kTagBytes> tag) const override;
  /// The whole MAC (RFC 4231's test vectors give it whole).
  void mac(std::span<const std::uint8_t> message, std::span<std::uint8_t, kMacBytes> out) const;

 private:
  Sha256 inner_;  ///< After K ⊕ ipad.
  Sha256 outer_;  ///< After K ⊕ opad.
};

}  // namespace irbnav::drivers::fixlink
