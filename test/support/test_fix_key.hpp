#pragma once
// A deterministic 32-byte fix-link key for the tests (different seeds, different keys). Test code.
#include <cstdint>

#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"

namespace irbnav::test {

inline platform::posix::FixKey testFixKey(std::uint8_t seed) {
  platform::posix::FixKey k;
  k.size = 32;
  for (std::size_t i = 0; i < k.size; ++i) k.bytes[i] = static_cast<std::uint8_t>(seed * 31 + 7 * i + 1);
  return k;
}

}  // namespace irbnav::test
