// The fix datagram (docs/formats.md, "Fix datagrams"): its byte layout, a round trip, and that no corruption is ever accepted:
// every single-bit flip of a signed datagram, every wrong length, another key's tag, and every
// non-finite or negative value, each with its reason.
#include "irbnav/drivers/fixlink/fix_datagram.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"
#include "test_fix_key.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::drivers::fixlink::DatagramVerdict;
using irbnav::drivers::fixlink::decodeFixDatagram;
using irbnav::drivers::fixlink::encodeFixDatagram;
using irbnav::drivers::fixlink::FixDatagram;
using irbnav::drivers::fixlink::kFixDatagramBytes;
using irbnav::test::testFixKey;
using irbnav::platform::posix::HmacSha256Authenticator;

namespace {

FixDatagram sampleFix() {
  FixDatagram f;
  f.sequence = 0x0102030405060708ull;
  f.t_capture_us = 123'456'789;
  f.t_send_us = 125'000'000;
  f.p_n_m = {1.25, -3.5, 0.75};
  f.has_attitude = true;
  f.q_nb = {0.9f, 0.1f, -0.3f, 0.3f};
  f.sigma_pos_m = 0.3f;
  f.sigma_att_rad = 0.0175f;
  return f;
}

}  // namespace

TEST_GROUP(FixDatagram){};

TEST(FixDatagram, TheLayoutIsTheDocumentedOne) {
  const HmacSha256Authenticator auth(testFixKey(1));
  std::array<std::uint8_t, kFixDatagramBytes> b{};
  encodeFixDatagram(sampleFix(), auth, b);
  CHECK_EQUAL(0, std::memcmp(b.data(), "IRBF", 4));
  CHECK_EQUAL(1, b[4]);       // version
  CHECK_EQUAL(0x01, b[5]);    // attitude flag
  CHECK_EQUAL(0, b[6] | b[7]);
  CHECK_EQUAL(0x08, b[8]);    // sequence, little-endian
  CHECK_EQUAL(0x01, b[15]);
  std::int64_t t = 0;
  for (int i = 0; i < 8; ++i) t |= static_cast<std::int64_t>(b[16 + i]) << (8 * i);
  CHECK_EQUAL(123'456'789, t);
  std::int64_t sent = 0;
  std::memcpy(&sent, &b[24], 8);  // this host is little-endian like the wire
  CHECK_EQUAL(125'000'000, sent);
  double east = 0.0;
  std::memcpy(&east, &b[32], 8);
  CHECK_EQUAL(1.25, east);
  float qz = 0.0f;
  std::memcpy(&qz, &b[68], 4);
  CHECK_EQUAL(0.3f, qz);
  float sigma = 0.0f;
  std::memcpy(&sigma, &b[72], 4);
  CHECK_EQUAL(0.3f, sigma);
  std::array<std::uint8_t, 32> mac{};
  auth.mac(std::span<const std::uint8_t>(b.data(), 80), mac);
  CHECK_EQUAL(96u, kFixDatagramBytes);
  CHECK_EQUAL(0, std::memcmp(mac.data(), &b[80], 16));  // the tag: HMAC-SHA256 of bytes 0-79, truncated
}

TEST(FixDatagram, RoundTripsWithAndWithoutAttitude) {
  const HmacSha256Authenticator auth(testFixKey(1));
  for (bool att : {true, false}) {
    FixDatagram f = sampleFix();
    f.has_attitude = att;
    std::array<std::uint8_t, kFixDatagramBytes> b{};
    encodeFixDatagram(f, auth, b);
    FixDatagram g;
    CHECK(DatagramVerdict::kOk == decodeFixDatagram(b, auth, g));
    CHECK_EQUAL(f.sequence, g.sequence);
    CHECK_EQUAL(f.t_capture_us, g.t_capture_us);
    CHECK_EQUAL(f.t_send_us, g.t_send_us);
    CHECK(f.p_n_m == g.p_n_m);
    CHECK_EQUAL(att, g.has_attitude);
    CHECK(f.q_nb == g.q_nb);
    CHECK_EQUAL(f.sigma_pos_m, g.sigma_pos_m);
    CHECK_EQUAL(f.sigma_att_rad, g.sigma_att_rad);
  }
}

TEST(FixDatagram, NoSingleBitFlipIsEverAccepted) {
  const HmacSha256Authenticator auth(testFixKey(1));
  std::array<std::uint8_t, kFixDatagramBytes> good{};
  encodeFixDatagram(sampleFix(), auth, good);
  int by_reason[8] = {};
  for (std::size_t i = 0; i < kFixDatagramBytes; ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      std::array<std::uint8_t, kFixDatagramBytes> b = good;
      b[i] ^= static_cast<std::uint8_t>(1u << bit);
      FixDatagram out;
      out.sequence = 77;
      const DatagramVerdict v = decodeFixDatagram(b, auth, out);
      CHECK(v != DatagramVerdict::kOk);
      CHECK_EQUAL(77u, out.sequence);  // nothing written
      ++by_reason[static_cast<int>(v)];
    }
  }
  CHECK_EQUAL(32, by_reason[static_cast<int>(DatagramVerdict::kBadMagic)]);
  CHECK_EQUAL(8, by_reason[static_cast<int>(DatagramVerdict::kBadVersion)]);
  CHECK_EQUAL(7 + 16, by_reason[static_cast<int>(DatagramVerdict::kBadFlags)]);  // flags bits 1-7, reserved
  CHECK_EQUAL((kFixDatagramBytes - 8) * 8 + 1, static_cast<std::size_t>(by_reason[static_cast<int>(DatagramVerdict::kBadTag)]));
}

TEST(FixDatagram, WrongLengthsAndOtherKeysAreRefused) {
  const HmacSha256Authenticator auth(testFixKey(1));
  const HmacSha256Authenticator other(testFixKey(2));
  std::array<std::uint8_t, kFixDatagramBytes + 1> b{};
  encodeFixDatagram(sampleFix(), auth, std::span<std::uint8_t, kFixDatagramBytes>(b.data(), kFixDatagramBytes));
  FixDatagram out;
  CHECK(DatagramVerdict::kBadLength == decodeFixDatagram(std::span(b.data(), kFixDatagramBytes - 1), auth, out));
  CHECK(DatagramVerdict::kBadLength == decodeFixDatagram(std::span(b.data(), kFixDatagramBytes + 1), auth, out));
  CHECK(DatagramVerdict::kBadLength == decodeFixDatagram(std::span<const std::uint8_t>(), auth, out));
  CHECK(DatagramVerdict::kBadTag == decodeFixDatagram(std::span(b.data(), kFixDatagramBytes), other, out));
  CHECK(DatagramVerdict::kOk == decodeFixDatagram(std::span(b.data(), kFixDatagramBytes), auth, out));
}

TEST(FixDatagram, NonFiniteOrNegativeValuesAreRefusedEvenWhenSigned) {
  const HmacSha256Authenticator auth(testFixKey(1));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto verdict = [&auth](const FixDatagram& f) {
    std::array<std::uint8_t, kFixDatagramBytes> b{};
    encodeFixDatagram(f, auth, b);
    FixDatagram out;
    return decodeFixDatagram(b, auth, out);
  };
  FixDatagram f = sampleFix();
  f.p_n_m[1] = std::numeric_limits<double>::infinity();
  CHECK(DatagramVerdict::kBadValue == verdict(f));
  f = sampleFix();
  f.q_nb[2] = nan;
  CHECK(DatagramVerdict::kBadValue == verdict(f));
  f.has_attitude = false;  // the attitude is not in use: its bytes do not matter
  CHECK(DatagramVerdict::kOk == verdict(f));
  f = sampleFix();
  f.sigma_pos_m = -0.1f;
  CHECK(DatagramVerdict::kBadValue == verdict(f));
  f = sampleFix();
  f.sigma_att_rad = nan;
  CHECK(DatagramVerdict::kBadValue == verdict(f));
  f = sampleFix();
  f.sigma_pos_m = std::numeric_limits<float>::infinity();
  CHECK(DatagramVerdict::kBadValue == verdict(f));
  f = sampleFix();
  f.t_send_us = f.t_capture_us - 1;  // sent before the image was taken
  CHECK(DatagramVerdict::kBadValue == verdict(f));
  f.t_send_us = f.t_capture_us;      // at once: allowed
  CHECK(DatagramVerdict::kOk == verdict(f));
}
