// HMAC-SHA256 (RFC 2104) over the portable SHA-256: hmac_sha256.hpp.
#include "irbnav/drivers/fixlink/hmac_sha256.hpp"

#include <array>

namespace irbnav::drivers::fixlink {

namespace {
constexpr std::uint8_t kInnerPad = 0x36;  // RFC 2104 §2: ipad
constexpr std::uint8_t kOuterPad = 0x5c;  // opad
}  // namespace

HmacSha256::HmacSha256(std::span<const std::uint8_t> key) {
  std::array<std::uint8_t, Sha256::kBlockBytes> k{};  // K padded with zeros to the block (§2, step 1)
  if (key.size() > Sha256::kBlockBytes) {
    Sha256 h;
    h.update(key);
    h.finish(std::span<std::uint8_t, Sha256::kDigestBytes>(k.data(), Sha256::kDigestBytes));
  } else {
    for (std::size_t i = 0; i < key.size(); ++i) k[i] = key[i];
  }
  std::array<std::uint8_t, Sha256::kBlockBytes> pad{};
  for (std::size_t i = 0; i < pad.size(); ++i) pad[i] = static_cast<std::uint8_t>(k[i] ^ kInnerPad);
  inner_.update(pad);
  for (std::size_t i = 0; i < pad.size(); ++i) pad[i] = static_cast<std::uint8_t>(k[i] ^ kOuterPad);
  outer_.update(pad);
  k.fill(0);  // the key's copy does not outlive the constructor
  pad.fill(0);
}

void HmacSha256::mac(std::span<const std::uint8_t> message, std::span<std::uint8_t, kMacBytes> out) const {
  Sha256 h = inner_;  // H(K ⊕ ipad, text) ...
  h.update(message);
  std::array<std::uint8_t, Sha256::kDigestBytes> inner_digest{};
  h.finish(inner_digest);
  h = outer_;  // ... then H(K ⊕ opad, that)
  h.update(inner_digest);
  h.finish(out);
}

void HmacSha256::sign(std::span<const std::uint8_t> message, std::span<std::uint8_t, kTagBytes> tag) const {
  std::array<std::uint8_t, kMacBytes> m{};
  mac(message, m);
  for (std::size_t i = 0; i < kTagBytes; ++i) tag[i] = m[i];
}

bool HmacSha256::verify(std::span<const std::uint8_t> message, std::span<const std::uint8_t, kTagBytes> tag) const {
  std::array<std::uint8_t, kMacBytes> m{};
  mac(message, m);
  std::uint8_t diff = 0;
  for (std::size_t i = 0; i < kTagBytes; ++i) diff = static_cast<std::uint8_t>(diff | (m[i] ^ tag[i]));
  return diff == 0;
}

}  // namespace irbnav::drivers::fixlink
