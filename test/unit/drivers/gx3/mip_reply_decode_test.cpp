// Replies of the Base, 3DM and System sets against docs/mip-protocol.md §8.2 (golden replies and the
// constructed NACK and device-information vectors) and its errata E3 and E4.
#include "irbnav/drivers/gx3/mip_reply_decode.hpp"

#include <cstring>

#include "mip_test_util.hpp"

#include "CppUTest/TestHarness.h"

namespace gx3 = irbnav::drivers::gx3;
using irbnav::test::Bytes;
using irbnav::test::framed;
using irbnav::test::hex;
using irbnav::test::view;

namespace {
gx3::CommandReplies decodeOne(const char* golden) {
  const Bytes b = hex(golden);
  CHECK_EQUAL(1u, framed(b).size());  // the vector frames, checksum included
  gx3::CommandReplies r;
  CHECK(gx3::decodeReplies(view(b), r) == gx3::ReplyDecodeStatus::kOk);
  return r;
}

Bytes rightJustified(const char* s) {
  Bytes out(16, ' ');
  const std::size_t n = std::strlen(s);
  std::memcpy(out.data() + 16 - n, s, n);
  return out;
}
}  // namespace

TEST_GROUP(MipReplyDecode){};

TEST(MipReplyDecode, AcksOfTheBaseSet) {
  const char* acks[][2] = {{"75 65 01 04 04 F1 01 00 D5 6A", "\x01"}, {"75 65 01 04 04 F1 02 00 D6 6C", "\x02"},
                           {"75 65 01 04 04 F1 06 00 DA 74", "\x06"}, {"75 65 01 04 04 F1 7E 00 52 64", "\x7E"}};
  for (const auto& a : acks) {
    const gx3::CommandReplies r = decodeOne(a[0]);
    CHECK_EQUAL(1u, r.ack_count);
    CHECK_EQUAL(static_cast<std::uint8_t>(a[1][0]), r.acks[0].command);
    CHECK_EQUAL(0u, r.acks[0].code);
    CHECK(r.ackFor(static_cast<std::uint8_t>(a[1][0])) != nullptr);
  }
}

TEST(MipReplyDecode, BuiltInTestResult) {
  const gx3::CommandReplies r = decodeOne("75 65 01 0A 04 F1 05 00 06 83 00 00 00 00 68 7D");  // G7
  CHECK(r.fields & gx3::kReplyBuiltInTest);
  CHECK_EQUAL(0u, r.bit_flags);
}

TEST(MipReplyDecode, TwoAcksInOnePacket) {
  const gx3::CommandReplies r = decodeOne("75 65 0C 08 04 F1 11 00 04 F1 11 00 FA B5");  // G12 reply
  CHECK_EQUAL(2u, r.ack_count);
  const gx3::CommandReplies s = decodeOne("75 65 0C 08 04 F1 08 00 04 F1 09 00 E9 6F");  // G21, corrected (E3)
  CHECK_EQUAL(2u, s.ack_count);
  CHECK_EQUAL(gx3::kCmdAhrsMessageFormat, s.acks[0].command);
  CHECK_EQUAL(gx3::kCmdGpsMessageFormat, s.acks[1].command);
}

TEST(MipReplyDecode, TheDcpsWrongChecksumOnPage19IsRejected) {
  CHECK_EQUAL(0u, framed(hex("75 65 0C 08 04 F1 08 00 04 F1 09 00 0F 0A")).size());  // E3 as printed
}

TEST(MipReplyDecode, BaseRates) {
  const gx3::CommandReplies a = decodeOne("75 65 0C 08 04 F1 06 00 04 83 03 E8 5B F5");  // G24
  CHECK(a.fields & gx3::kReplyAhrsBaseRate);
  CHECK_EQUAL(1000u, a.ahrs_base_rate_hz);
  const gx3::CommandReplies g = decodeOne("75 65 0C 08 04 F1 07 00 04 84 00 04 76 14");  // G25
  CHECK_EQUAL(4u, g.gps_base_rate_hz);
}

TEST(MipReplyDecode, FormatReadBacksAsCorrectedByErratumE4) {
  const gx3::CommandReplies a = decodeOne("75 65 0C 0D 04 F1 08 00 09 80 02 03 00 0A 04 00 0A 96 06");
  CHECK(a.fields & gx3::kReplyAhrsFormat);
  CHECK_EQUAL(2u, a.ahrs_format.count);
  CHECK_EQUAL(0x03u, a.ahrs_format.entries[0].descriptor);
  CHECK_EQUAL(10u, a.ahrs_format.entries[1].decimation);
  const gx3::CommandReplies g = decodeOne("75 65 0C 0D 04 F1 09 00 09 81 02 03 00 04 05 00 04 8D FE");
  CHECK_EQUAL(2u, g.gps_format.count);
  CHECK_EQUAL(0x05u, g.gps_format.entries[1].descriptor);
  CHECK_EQUAL(4u, g.gps_format.entries[1].decimation);
}

TEST(MipReplyDecode, AFormatWhoseCountDisagreesWithItsLengthIsMalformed) {
  // E4's lesson: never trust the field length alone. N = 3 in a field that carries two entries.
  gx3::MipPacketBuilder b(gx3::kSet3dm);
  gx3::BeWriter& ack = b.beginField(gx3::kFieldAckNack);
  ack.u8(gx3::kCmdAhrsMessageFormat);
  ack.u8(0);
  gx3::BeWriter& w = b.beginField(0x80);
  w.u8(3);
  for (int i = 0; i < 2; ++i) {
    w.u8(0x04);
    w.u16(10);
  }
  CHECK(b.finish());
  const Bytes p = irbnav::test::toBytes(b.packet());
  gx3::CommandReplies r;
  CHECK(gx3::decodeReplies(view(p), r) == gx3::ReplyDecodeStatus::kMalformedField);
}

TEST(MipReplyDecode, ConstructedNack) {
  const gx3::CommandReplies r = decodeOne("75 65 0C 04 04 F1 55 01 35 55");
  CHECK_EQUAL(1u, r.ack_count);
  CHECK_EQUAL(0x55u, r.acks[0].command);
  CHECK_EQUAL(static_cast<std::uint8_t>(gx3::MipAckCode::kUnknownCommand), r.acks[0].code);
  STRCMP_EQUAL("unknown command", gx3::mipAckCodeName(r.acks[0].code));
  STRCMP_EQUAL("unknown error code", gx3::mipAckCodeName(0x42));
}

TEST(MipReplyDecode, ConstructedDeviceInformation) {
  // §8.2: the header, five right-justified 16-byte strings, checksum A1 56.
  const Bytes p = irbnav::test::concat({hex("75 65 01 58 04 F1 03 00 54 81 04 4E"), rightJustified("3DM-GX3-35"),
                                        rightJustified("6225-4220"), rightJustified("6225-01319"),
                                        rightJustified("I042Y"), rightJustified("5g, 300d/s"), hex("A1 56")});
  CHECK_EQUAL(1u, framed(p).size());
  gx3::CommandReplies r;
  CHECK(gx3::decodeReplies(view(p), r) == gx3::ReplyDecodeStatus::kOk);
  CHECK(r.fields & gx3::kReplyDeviceInfo);
  CHECK_EQUAL(1102u, r.device_info.firmware_version);  // 0x044E: firmware 1.1.02
  STRCMP_EQUAL("3DM-GX3-35", r.device_info.model_name.data());
  STRCMP_EQUAL("6225-4220", r.device_info.model_number.data());
  STRCMP_EQUAL("6225-01319", r.device_info.serial_number.data());
  STRCMP_EQUAL("I042Y", r.device_info.lot_number.data());
  STRCMP_EQUAL("5g, 300d/s", r.device_info.options.data());
}

TEST(MipReplyDecode, DeviceInformationOfTheWrongLengthIsMalformed) {
  gx3::MipPacketBuilder b(gx3::kSetBase);
  b.beginField(0x81).u16(1102);  // no strings
  CHECK(b.finish());
  const Bytes p = irbnav::test::toBytes(b.packet());
  gx3::CommandReplies r;
  CHECK(gx3::decodeReplies(view(p), r) == gx3::ReplyDecodeStatus::kMalformedField);
}

TEST(MipReplyDecode, SystemAndOtherReplyFields) {
  gx3::MipPacketBuilder b(gx3::kSet3dm);
  b.beginField(gx3::kFieldAckNack).u16(0x4000);  // ACK of 0x40
  b.beginField(0x87).u32(921600);
  b.beginField(0x85).u16(0x0101);
  b.beginField(0x93).u8(1);
  b.beginField(0xEE).u8(7);  // a reply field nobody knows: skipped, counted
  CHECK(b.finish());
  const Bytes p = irbnav::test::toBytes(b.packet());
  gx3::CommandReplies r;
  // 0x93 with one byte instead of five is malformed: the whole packet is rejected.
  CHECK(gx3::decodeReplies(view(p), r) == gx3::ReplyDecodeStatus::kMalformedField);

  gx3::MipPacketBuilder c(gx3::kSet3dm);
  c.beginField(gx3::kFieldAckNack).u16(0x4000);
  c.beginField(0x87).u32(921600);
  c.beginField(0x85).u16(0x0101);
  c.beginField(0xEE).u8(7);
  CHECK(c.finish());
  const Bytes q = irbnav::test::toBytes(c.packet());
  CHECK(gx3::decodeReplies(view(q), r) == gx3::ReplyDecodeStatus::kOk);
  CHECK_EQUAL(921600u, r.baud);
  CHECK_EQUAL(1u, r.stream_device);
  CHECK_EQUAL(1u, r.stream_enabled);
  CHECK_EQUAL(1u, r.unknown_fields);

  gx3::MipPacketBuilder s(gx3::kSetSystem);
  s.beginField(gx3::kFieldAckNack).u16(0x1000);
  s.beginField(0x90).u8(1);
  CHECK(s.finish());
  const Bytes t = irbnav::test::toBytes(s.packet());
  CHECK(gx3::decodeReplies(view(t), r) == gx3::ReplyDecodeStatus::kOk);
  CHECK(r.fields & gx3::kReplyCommMode);
  CHECK_EQUAL(1u, r.comm_mode);
}

TEST(MipReplyDecode, DataSetsAreNotReplies) {
  gx3::CommandReplies r;
  const Bytes accel = hex("75 65 80 0E 0E 04 3F 80 00 00 40 00 00 00 C0 40 00 00 79 ED");
  CHECK(gx3::decodeReplies(view(accel), r) == gx3::ReplyDecodeStatus::kNotCommandSet);
}

TEST(MipReplyDecode, CommandsAreCountedNotMistakenForReplies) {
  // G37: a valid multi-command packet (function 0x00, E6): no ACK, two command fields.
  const gx3::CommandReplies r =
      decodeOne("75 65 0C 14 0A 08 00 02 03 00 0A 04 00 0A 0A 09 00 02 04 00 04 06 00 04 50 98");
  CHECK_EQUAL(0u, r.ack_count);
  CHECK_EQUAL(2u, r.command_fields);
  CHECK_EQUAL(0u, r.fields);
}
