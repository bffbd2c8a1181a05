// The solution record's bytes (docs/formats.md, "Solution stream", binary): each field at its offset,
// little-endian; the round trip; an invalid record's zeros; version 1 still read; every malformed record
// refused with the output untouched.
#include "irbnav/drivers/fixlink/solution_record.hpp"

#include <array>
#include <cmath>
#include <cstring>

#include "CppUTest/TestHarness.h"

namespace fl = irbnav::drivers::fixlink;

namespace {

fl::SolutionRecord sample() {
  fl::SolutionRecord r;
  r.seq = 0x0102030405060708ull;
  r.t_mono_us = 58'812'345'678;
  r.t_us = 12'500'000;
  r.status = fl::SolutionStatus::kCoasting;
  r.valid = true;
  r.corrected = true;
  r.p_n_m[0] = 1.5;
  r.p_n_m[1] = -2.25;
  r.p_n_m[2] = 0.125;
  r.v_n_mps[1] = 1.25f;
  r.q_nb[0] = 0.5f;
  r.q_nb[3] = -0.5f;
  r.fix_age_s = 0.75f;
  r.fixes_applied = 7;
  r.fixes_rejected = 3;
  r.r95_m = 0.82f;
  return r;
}

}  // namespace

TEST_GROUP(SolutionRecord){};

TEST(SolutionRecord, EachFieldSitsAtItsOffsetLittleEndian) {
  std::array<std::uint8_t, fl::kSolutionRecordBytes> b{};
  fl::encodeSolutionRecord(sample(), b);
  MEMCMP_EQUAL("IRBS", b.data(), 4);
  CHECK_EQUAL(2, b[4]);
  CHECK_EQUAL(2, b[5]);            // coasting
  CHECK_EQUAL(0x0F, b[6]);         // valid, corrected, fix age and radius known
  CHECK_EQUAL(0, b[7]);
  CHECK_EQUAL(0x08, b[8]);         // seq's low byte first
  CHECK_EQUAL(0x01, b[15]);
  const std::uint8_t minus_2_25[8] = {0, 0, 0, 0, 0, 0, 0x02, 0xC0};  // IEEE-754 -2.25, little-endian
  MEMCMP_EQUAL(minus_2_25, b.data() + 40, 8);
  const std::uint8_t one_25f[4] = {0, 0, 0xA0, 0x3F};
  MEMCMP_EQUAL(one_25f, b.data() + 60, 4);
  CHECK_EQUAL(7, b[88]);
  CHECK_EQUAL(3, b[92]);
  float r95 = 0.0f;
  std::memcpy(&r95, b.data() + 96, 4);
  CHECK_EQUAL(0.82f, r95);
}

TEST(SolutionRecord, RoundTripsAndAnInvalidRecordCarriesZerosAndNoRadius) {
  std::array<std::uint8_t, fl::kSolutionRecordBytes> b{};
  fl::encodeSolutionRecord(sample(), b);
  fl::SolutionRecord r;
  CHECK_TRUE(fl::decodeSolutionRecord(b, r));
  CHECK_EQUAL(sample().seq, r.seq);
  CHECK_EQUAL(sample().t_mono_us, r.t_mono_us);
  CHECK_EQUAL(sample().t_us, r.t_us);
  CHECK_TRUE(r.status == fl::SolutionStatus::kCoasting);
  CHECK_TRUE(r.valid && r.corrected);
  CHECK_EQUAL(-2.25, r.p_n_m[1]);
  CHECK_EQUAL(-0.5f, r.q_nb[3]);
  CHECK_EQUAL(0.75f, r.fix_age_s);
  CHECK_EQUAL(0.82f, r.r95_m);
  fl::SolutionRecord invalid = sample();
  invalid.valid = false;
  invalid.fix_age_s = -3.0f;
  fl::encodeSolutionRecord(invalid, b);
  CHECK_EQUAL(0x02, b[6]);  // corrected only: no radius without a position, no fix age
  CHECK_TRUE(fl::decodeSolutionRecord(b, r));
  CHECK_EQUAL(0.0, r.p_n_m[0]);
  CHECK_EQUAL(1.0f, r.q_nb[0]);
  CHECK_EQUAL(0.0f, r.q_nb[3]);
  CHECK_EQUAL(-1.0f, r.fix_age_s);
  CHECK_EQUAL(-1.0f, r.r95_m);
}

// What a navigator sends before its first sample (the firmware does, on UART2): not valid, its IMU time
// unknown. It is read; a valid record with an unknown IMU time is not.
TEST(SolutionRecord, AnInvalidRecordBeforeTheFirstSampleIsReadWithItsTimeUnknown) {
  fl::SolutionRecord before = sample();
  before.valid = false;
  before.status = fl::SolutionStatus::kInitialising;
  before.t_us = irbnav::hal::kTimeUnknownUs;
  std::array<std::uint8_t, fl::kSolutionRecordBytes> b{};
  fl::encodeSolutionRecord(before, b);
  fl::SolutionRecord r;
  CHECK_TRUE(fl::decodeSolutionRecord(b, r));
  CHECK_FALSE(r.valid);
  CHECK_EQUAL(irbnav::hal::kTimeUnknownUs, r.t_us);
  before.valid = true;
  fl::encodeSolutionRecord(before, b);
  fl::SolutionRecord untouched = sample();
  CHECK_FALSE(fl::decodeSolutionRecord(b, untouched));
  CHECK_EQUAL(sample().t_us, untouched.t_us);
}

TEST(SolutionRecord, VersionOneIsReadAndEveryMalformedRecordIsRefusedUntouched) {
  std::array<std::uint8_t, fl::kSolutionRecordBytes> b{};
  fl::SolutionRecord s = sample();
  s.r95_m = -1.0f;
  fl::encodeSolutionRecord(s, b);
  b[4] = 1;
  b[6] = 0x07;
  fl::SolutionRecord r;
  CHECK_TRUE(fl::decodeSolutionRecord(std::span<const std::uint8_t>(b.data(), fl::kSolutionRecordV1Bytes), r));
  CHECK_EQUAL(7u, r.fixes_applied);
  CHECK_EQUAL(-1.0f, r.r95_m);
  fl::encodeSolutionRecord(sample(), b);
  fl::SolutionRecord untouched;
  untouched.seq = 99;
  auto refused = [&](std::span<const std::uint8_t> bytes) {
    fl::SolutionRecord out = untouched;
    return !fl::decodeSolutionRecord(bytes, out) && out.seq == 99;
  };
  CHECK_TRUE(refused(std::span<const std::uint8_t>(b.data(), 99)));  // length
  auto with = [&](std::size_t at, std::uint8_t v) {
    auto c = b;
    c[at] = v;
    return c;
  };
  CHECK_TRUE(refused(with(0, 'X')));   // magic
  CHECK_TRUE(refused(with(4, 3)));     // version
  CHECK_TRUE(refused(with(6, 0x1F)));  // an unknown flag
  CHECK_TRUE(refused(with(7, 1)));     // reserved
  auto far = b;
  const float far_m = 2e6f;  // beyond the radius's plausibility
  std::memcpy(far.data() + 96, &far_m, 4);
  CHECK_TRUE(refused(far));
  for (const std::size_t at : {16u, 24u}) {  // t_mono_us, t_us beyond any clock
    auto c = b;
    for (std::size_t i = at; i < at + 8; ++i) c[i] = 0x7F;
    CHECK_TRUE(refused(c));
  }
  for (const double bad : {1e300, std::nan("")}) {  // a valid position beyond the Earth, or NaN
    fl::SolutionRecord out = sample();
    out.p_n_m[0] = bad;
    auto c = b;
    fl::encodeSolutionRecord(out, c);
    CHECK_TRUE(refused(c));
  }
}
