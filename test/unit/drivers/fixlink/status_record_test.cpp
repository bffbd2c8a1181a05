// The status record's bytes (docs/formats.md, "Status record"): each count at its offset, little-endian,
// saturated at 2^32 - 1; the round trip; malformed records refused with the output untouched.
#include "irbnav/drivers/fixlink/status_record.hpp"

#include <array>

#include "CppUTest/TestHarness.h"

namespace fl = irbnav::drivers::fixlink;

TEST_GROUP(StatusRecord){};

TEST(StatusRecord, EachCountSitsAtItsOffsetAndSaturates) {
  fl::StatusRecord r;
  r.t_mono_us = 0x000F020304050608;  // under 2^52 µs: a time a clock can hold
  r.samples = 4473;
  r.fixes_refused = 21;
  r.worst_work_us = 30'493;
  r.statuses_dropped = 0x1'0000'0005ull;  // beyond 32 bits: saturated
  r.longest_silence_ms = 2'004;
  r.refused_bad_tag = 6;
  r.fix_frames_dropped = 3;
  std::array<std::uint8_t, fl::kStatusRecordBytes> b{};
  fl::encodeStatusRecord(r, b);
  MEMCMP_EQUAL("IRBT", b.data(), 4);
  CHECK_EQUAL(2, b[4]);
  CHECK_EQUAL(0x08, b[8]);
  CHECK_EQUAL(0x0F, b[14]);
  CHECK_EQUAL(4473 & 0xFF, b[16]);
  CHECK_EQUAL(4473 >> 8, b[17]);
  CHECK_EQUAL(21, b[40]);
  CHECK_EQUAL(30'493 & 0xFF, b[64]);
  CHECK_EQUAL(30'493 >> 8, b[65]);
  for (std::size_t i = 76; i < 80; ++i) CHECK_EQUAL(0xFF, b[i]);
  CHECK_EQUAL(2'004 & 0xFF, b[84]);
  CHECK_EQUAL(2'004 >> 8, b[85]);
  CHECK_EQUAL(6, b[88]);
  CHECK_EQUAL(3, b[116]);
  fl::StatusRecord d;
  CHECK_TRUE(fl::decodeStatusRecord(b, d));
  CHECK_EQUAL(r.t_mono_us, d.t_mono_us);
  CHECK_EQUAL(4473u, d.samples);
  CHECK_EQUAL(21u, d.fixes_refused);
  CHECK_EQUAL(30'493u, d.worst_work_us);
  CHECK_EQUAL(0xFFFFFFFFu, d.statuses_dropped);
  CHECK_EQUAL(0u, d.fixes_applied);
  CHECK_EQUAL(2'004u, d.longest_silence_ms);
  CHECK_EQUAL(6u, d.refused_bad_tag);
  CHECK_EQUAL(3u, d.fix_frames_dropped);
}

TEST(StatusRecord, AVersion1RecordStillReadsWithoutTheReasons) {
  fl::StatusRecord r;
  r.samples = 17;
  r.longest_silence_ms = 9;
  r.refused_bad_tag = 6;
  std::array<std::uint8_t, fl::kStatusRecordBytes> b{};
  fl::encodeStatusRecord(r, b);
  b[4] = 1;  // version 1: the first 88 bytes
  fl::StatusRecord d;
  CHECK_TRUE(fl::decodeStatusRecord(std::span<const std::uint8_t>(b.data(), fl::kStatusRecordV1Bytes), d));
  CHECK_EQUAL(17u, d.samples);
  CHECK_EQUAL(9u, d.longest_silence_ms);
  CHECK_EQUAL(0u, d.refused_bad_tag);
  CHECK_FALSE(fl::decodeStatusRecord(b, d));  // 120 bytes claiming version 1
}

TEST(StatusRecord, MalformedRecordsAreRefusedUntouched) {
  std::array<std::uint8_t, fl::kStatusRecordBytes> b{};
  fl::encodeStatusRecord(fl::StatusRecord{}, b);
  fl::StatusRecord untouched;
  untouched.samples = 99;
  auto refused = [&](std::span<const std::uint8_t> bytes) {
    fl::StatusRecord out = untouched;
    return !fl::decodeStatusRecord(bytes, out) && out.samples == 99;
  };
  CHECK_TRUE(refused(std::span<const std::uint8_t>(b.data(), 119)));
  CHECK_TRUE(refused(std::span<const std::uint8_t>(b.data(), fl::kStatusRecordV1Bytes)));  // version 2 cut at 88
  for (std::size_t at : {0u, 4u, 5u, 7u}) {
    auto c = b;
    c[at] ^= 0x40;
    CHECK_TRUE(refused(c));
  }
  auto huge = b;
  for (std::size_t i = 8; i < 16; ++i) huge[i] = 0x7F;  // t_mono_us beyond any clock
  CHECK_TRUE(refused(huge));
  fl::StatusRecord ok = untouched;
  CHECK_TRUE(fl::decodeStatusRecord(b, ok));
  CHECK_EQUAL(0u, ok.samples);
}
