// HMAC-SHA256 over nettle against RFC 4231's test vectors, the truncated tag, constant-time verification's
// verdicts, and the key file's checks (permissions, ownership, format), each with its message.
#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "CppUTest/TestHarness.h"
#include "test_bytes.hpp"

using irbnav::platform::posix::FixKey;
using irbnav::platform::posix::HmacSha256Authenticator;
using irbnav::platform::posix::loadFixKeyFile;
using irbnav::test::bytesOf;
using irbnav::test::hex;

namespace {

struct TempKeyFile {
  std::string path;
  TempKeyFile(const std::string& content, mode_t mode) {
    path = (std::filesystem::temp_directory_path() / ("irbnav_key_" + std::to_string(::getpid()) + "_" +
                                                      std::to_string(counter()++)))
               .string();
    std::ofstream(path) << content;
    ::chmod(path.c_str(), mode);
  }
  ~TempKeyFile() { std::filesystem::remove(path); }
  static int& counter() {
    static int n = 0;
    return n;
  }
};

}  // namespace

TEST_GROUP(HmacSha256Authenticator){};

TEST(HmacSha256Authenticator, MatchesRfc4231TestCase1) {
  FixKey key;
  key.size = 20;
  for (std::size_t i = 0; i < key.size; ++i) key.bytes[i] = 0x0b;
  const HmacSha256Authenticator auth(key);
  std::array<std::uint8_t, 32> mac{};
  auth.mac(bytesOf("Hi There"), mac);
  STRCMP_EQUAL("b0344c61d8db38535ca8afceaf0bf12b881dc200c9833da726e9376c2e32cff7", hex(mac).c_str());
  std::array<std::uint8_t, 16> tag{};
  auth.sign(bytesOf("Hi There"), tag);
  STRCMP_EQUAL("b0344c61d8db38535ca8afceaf0bf12b", hex(tag).c_str());  // the first 16 bytes
  CHECK(auth.verify(bytesOf("Hi There"), tag));
  CHECK_FALSE(auth.verify(bytesOf("Hi there"), tag));
  tag[15] ^= 0x01;
  CHECK_FALSE(auth.verify(bytesOf("Hi There"), tag));
}

TEST(HmacSha256Authenticator, MatchesOpensslWithAKeyOfAWholeBlock) {
  // A 64-byte key (one SHA-256 block, the longest FixKey holds), against an independent implementation:
  // printf 'abc' | openssl dgst -sha256 -mac HMAC -macopt hexkey:<aa × 64>.
  FixKey key;
  key.size = 64;
  for (std::size_t i = 0; i < key.size; ++i) key.bytes[i] = 0xaa;
  const HmacSha256Authenticator auth(key);
  std::array<std::uint8_t, 32> mac{};
  auth.mac(bytesOf("abc"), mac);
  STRCMP_EQUAL("2f8cff867f2668ca93d3c5b03ba9f816746742eda349b3bc4bb35aa27816754c", hex(mac).c_str());
}

TEST(HmacSha256Authenticator, AKeyFileOfItsOwnerOnlyIsRead) {
  const TempKeyFile f("000102030405060708090a0b0c0d0e0f101112131415161718191a1b1c1d1e1f\n", 0600);
  FixKey key;
  std::string err;
  CHECK_TRUE(loadFixKeyFile(f.path, key, err));
  CHECK_EQUAL(32u, key.size);
  CHECK_EQUAL(0x1f, key.bytes[31]);
  const TempKeyFile ro("00112233445566778899AABBCCDDEEFF", 0400);
  CHECK_TRUE(loadFixKeyFile(ro.path, key, err));
  CHECK_EQUAL(16u, key.size);
  CHECK_EQUAL(0xff, key.bytes[15]);
}

TEST(HmacSha256Authenticator, AKeyFileOthersMayReadIsRefusedAndSaysHowToFixIt) {
  const TempKeyFile f("000102030405060708090a0b0c0d0e0f", 0644);
  FixKey key;
  std::string err;
  CHECK_FALSE(loadFixKeyFile(f.path, key, err));
  CHECK(err.find("mode 0644") != std::string::npos);
  CHECK(err.find("chmod 600") != std::string::npos);
}

TEST(HmacSha256Authenticator, MalformedKeyFilesAreRefusedWithTheReason) {
  FixKey key;
  std::string err;
  const TempKeyFile short_key("0011223344556677", 0600);
  CHECK_FALSE(loadFixKeyFile(short_key.path, key, err));
  CHECK(err.find("expected 32-128 hex digits") != std::string::npos);
  const TempKeyFile odd("000102030405060708090a0b0c0d0e0f1", 0600);
  CHECK_FALSE(loadFixKeyFile(odd.path, key, err));
  const TempKeyFile not_hex("000102030405060708090a0b0c0d0e0g", 0600);
  CHECK_FALSE(loadFixKeyFile(not_hex.path, key, err));
  CHECK(err.find("character 32 is not a hex digit") != std::string::npos);
  CHECK_FALSE(loadFixKeyFile("/nonexistent/irbnav.key", key, err));
  CHECK(err.find("No such file") != std::string::npos);
  const std::string link = short_key.path + ".link";
  std::filesystem::create_symlink(short_key.path, link);
  CHECK_FALSE(loadFixKeyFile(link, key, err));  // O_NOFOLLOW: a link could point anywhere
  std::filesystem::remove(link);
  CHECK_EQUAL(0u, key.size);  // nothing written by any refusal
}

TEST(HmacSha256Authenticator, EveryKeyLengthAroundTheLongestIsReadExactlyOrRefused) {
  // The longest key is 128 hex digits; 130 once passed the read-size check and wrote past the key's bytes.
  // Each length from 120 to 140, with and without a line end: the even ones up to 128 read back to exactly
  // the file's bytes, every other is refused and leaves the key untouched.
  for (std::size_t digits = 120; digits <= 140; ++digits) {
    for (const char* end : {"", "\n", "\r\n"}) {
      std::string text;
      for (std::size_t i = 0; i < digits; ++i) text += "0123456789abcdef"[(i * 7 + 3) % 16];
      const TempKeyFile f(text + end, 0600);
      FixKey key;
      key.bytes.fill(0x5a);
      std::string err;
      const bool ok = loadFixKeyFile(f.path, key, err);
      const bool expected = digits % 2 == 0 && digits <= 128;
      CHECK_EQUAL_TEXT(expected, ok, ("digits " + std::to_string(digits) + ": " + err).c_str());
      if (ok) {
        CHECK_EQUAL(digits / 2, key.size);
        STRCMP_EQUAL(text.c_str(), hex(std::span<const std::uint8_t>(key.bytes.data(), key.size)).c_str());
      } else {
        CHECK_EQUAL(0u, key.size);
        CHECK_EQUAL(0x5a, key.bytes[63]);
        CHECK(err.find(digits > 128 ? "longer than 128 hex digits" : "an even count") != std::string::npos);
      }
    }
  }
}
