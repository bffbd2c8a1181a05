// The portable SHA-256 and HMAC-SHA256 the firmware verifies fixes with: FIPS 180-4's examples (the NIST
// vectors) and RFC 4231's, any chunking of the input giving the digest of the whole, and the MAC equal to
// nettle's (the host's authenticator) for every key length the key file admits and messages of 0-300 bytes.
#include "irbnav/drivers/fixlink/hmac_sha256.hpp"

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "CppUTest/TestHarness.h"
#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"
#include "test_bytes.hpp"

using irbnav::drivers::fixlink::HmacSha256;
using irbnav::drivers::fixlink::Sha256;
using irbnav::test::bytesOf;
using irbnav::test::hex;

namespace {

std::string sha256Hex(std::span<const std::uint8_t> data) {
  Sha256 h;
  h.update(data);
  std::array<std::uint8_t, 32> d{};
  h.finish(d);
  return hex(d);
}

// A fixed pseudo-random byte sequence (a 32-bit LCG's high byte).
std::vector<std::uint8_t> pseudoRandomBytes(std::size_t n, std::uint32_t seed) {
  std::vector<std::uint8_t> v(n);
  for (std::uint8_t& x : v) {
    seed = seed * 1664525U + 1013904223U;
    x = static_cast<std::uint8_t>(seed >> 24);
  }
  return v;
}

}  // namespace

TEST_GROUP(Sha256){};

TEST(Sha256, GivesTheStandardsExampleDigests) {
  // FIPS 180-4's examples (NIST's SHA256.pdf): "abc", the two-block 448-bit message, and the empty message.
  STRCMP_EQUAL("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad", sha256Hex(bytesOf("abc")).c_str());
  STRCMP_EQUAL("248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1",
               sha256Hex(bytesOf("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")).c_str());
  STRCMP_EQUAL("e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855", sha256Hex({}).c_str());
}

TEST(Sha256, AMillionAsFedInUnevenPiecesGiveTheDigestOfTheWhole) {
  // One million 'a' (NIST's long example), in pieces of 1 to 131 bytes that straddle the 64-byte blocks.
  const std::vector<std::uint8_t> a(1'000'000, 'a');
  Sha256 h;
  std::size_t at = 0;
  for (std::size_t piece = 1; at < a.size(); piece = piece % 131 + 1) {
    const std::size_t n = piece < a.size() - at ? piece : a.size() - at;
    h.update(std::span<const std::uint8_t>(a.data() + at, n));
    at += n;
  }
  std::array<std::uint8_t, 32> d{};
  h.finish(d);
  STRCMP_EQUAL("cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0", hex(d).c_str());
}

TEST(Sha256, EveryLengthAroundThePaddingsBoundaryMatchesTheOneShotDigestAfterAReset) {
  // Lengths 0-130 cover the padding's three cases (room for the length in the last block, not, exactly full);
  // a byte at a time must equal the whole at once, and reset() must forget what came before.
  const std::vector<std::uint8_t> m = pseudoRandomBytes(130, 7);
  Sha256 bytewise;
  for (std::size_t n = 0; n <= m.size(); ++n) {
    bytewise.reset();
    bytewise.update(bytesOf("left over from before"));
    bytewise.reset();
    for (std::size_t i = 0; i < n; ++i) bytewise.update(std::span<const std::uint8_t>(m.data() + i, 1));
    std::array<std::uint8_t, 32> d{};
    bytewise.finish(d);
    STRCMP_EQUAL(sha256Hex(std::span<const std::uint8_t>(m.data(), n)).c_str(), hex(d).c_str());
  }
}

TEST_GROUP(HmacSha256){};

TEST(HmacSha256, MatchesRfc4231sTestCases) {
  // Case 1: a 20-byte key; case 2: a key shorter than the tag; case 6: a key longer than a block, hashed first.
  const std::vector<std::uint8_t> key1(20, 0x0b), key6(131, 0xaa);
  std::array<std::uint8_t, 32> m{};
  HmacSha256(key1).mac(bytesOf("Hi There"), m);
  STRCMP_EQUAL("b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7", hex(m).c_str());
  HmacSha256(bytesOf("Jefe")).mac(bytesOf("what do ya want for nothing?"), m);
  STRCMP_EQUAL("5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843", hex(m).c_str());
  HmacSha256(key6).mac(bytesOf("Test Using Larger Than Block-Size Key - Hash Key First"), m);
  STRCMP_EQUAL("60e431591ee0b67f0d8a26aacbf5b77f8e0bc6213728c5140546040f0ee37f54", hex(m).c_str());
}

TEST(HmacSha256, GivesNettlesMacForEveryKeyLengthAndMessagesOfZeroTo300Bytes) {
  using irbnav::platform::posix::FixKey;
  using irbnav::platform::posix::HmacSha256Authenticator;
  const std::vector<std::uint8_t> message = pseudoRandomBytes(300, 11);
  std::size_t compared = 0;
  for (std::size_t key_len = irbnav::platform::posix::kFixKeyMinBytes; key_len <= irbnav::platform::posix::kFixKeyMaxBytes;
       ++key_len) {
    FixKey key;
    key.size = key_len;
    const std::vector<std::uint8_t> k = pseudoRandomBytes(key_len, static_cast<std::uint32_t>(key_len));
    std::memcpy(key.bytes.data(), k.data(), key_len);
    const HmacSha256Authenticator nettle(key);
    const HmacSha256 portable(std::span<const std::uint8_t>(k.data(), key_len));
    for (std::size_t n = 0; n <= message.size(); n += key_len % 7 + 1) {
      const std::span<const std::uint8_t> msg(message.data(), n);
      std::array<std::uint8_t, 32> a{}, b{};
      nettle.mac(msg, a);
      portable.mac(msg, b);
      CHECK_TRUE_TEXT(a == b, ("key " + std::to_string(key_len) + " B, message " + std::to_string(n) + " B").c_str());
      std::array<std::uint8_t, 16> tag{};
      nettle.sign(msg, tag);
      CHECK_TRUE(portable.verify(msg, tag));  // the host signs, the firmware verifies
      ++compared;
    }
  }
  CHECK(compared > 1000);
}

TEST(HmacSha256, RefusesEveryTagWithOneBitChangedAndTheMessageWithOneByteChanged) {
  const std::vector<std::uint8_t> key = pseudoRandomBytes(32, 3), message = pseudoRandomBytes(80, 5);
  const HmacSha256 auth(key);
  std::array<std::uint8_t, 16> tag{};
  auth.sign(message, tag);
  CHECK_TRUE(auth.verify(message, tag));
  for (std::size_t bit = 0; bit < 8 * tag.size(); ++bit) {
    std::array<std::uint8_t, 16> t = tag;
    t[bit / 8] ^= static_cast<std::uint8_t>(1U << (bit % 8));
    CHECK_FALSE(auth.verify(message, t));
  }
  for (std::size_t i = 0; i < message.size(); ++i) {
    std::vector<std::uint8_t> m = message;
    m[i] ^= 0x80;
    CHECK_FALSE(auth.verify(m, tag));
  }
  CHECK_FALSE(HmacSha256(pseudoRandomBytes(32, 4)).verify(message, tag));  // another key
}
