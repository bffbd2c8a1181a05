// Command encoding, byte-exact against the golden vectors of docs/mip-protocol.md §8.2 (G1-G33,
// errata E3-E7 applied as docs/mip-protocol.md §8.3 says).
#include "irbnav/drivers/gx3/mip_commands.hpp"

#include "mip_test_util.hpp"

#include "CppUTest/TestHarness.h"

namespace gx3 = irbnav::drivers::gx3;
using irbnav::test::Bytes;
using irbnav::test::hex;
using irbnav::test::toBytes;
using irbnav::test::toHex;

namespace {
void checkPacket(const char* golden, const gx3::MipPacket& p) {
  CHECK(p.ok());
  STRCMP_EQUAL(toHex(hex(golden)).c_str(), toHex(toBytes(p)).c_str());
}
}  // namespace

TEST_GROUP(MipCommands){};

TEST(MipCommands, BaseSet) {
  checkPacket("75 65 01 02 02 01 E0 C6", gx3::encodePing());               // G1
  checkPacket("75 65 01 02 02 02 E1 C7", gx3::encodeSetIdle());            // G3
  checkPacket("75 65 01 02 02 06 E5 CB", gx3::encodeResume());             // G4
  checkPacket("75 65 01 02 02 03 E2 C8", gx3::encodeGetDeviceInfo());      // G5
  checkPacket("75 65 01 02 02 04 E3 C9", gx3::encodeGetDescriptorSets());  // G6
  checkPacket("75 65 01 02 02 05 E4 CA", gx3::encodeBuiltInTest());        // G7
  checkPacket("75 65 01 02 02 7E 5D 43", gx3::encodeDeviceReset());        // G8, 2-byte form (E7)
}

TEST(MipCommands, StreamControl) {
  const gx3::Gx3Stream both[] = {gx3::Gx3Stream::kAhrs, gx3::Gx3Stream::kGps};
  const gx3::Gx3Stream ahrs[] = {gx3::Gx3Stream::kAhrs};
  const gx3::Gx3Stream gps[] = {gx3::Gx3Stream::kGps};
  checkPacket("75 65 0C 0A 05 11 01 01 00 05 11 01 02 00 21 C3",
              gx3::encodeStreamControl(gx3::MipFunction::kApply, both, false));  // G12
  checkPacket("75 65 0C 0A 05 11 01 01 01 05 11 01 02 01 23 CA",
              gx3::encodeStreamControl(gx3::MipFunction::kApply, both, true));  // G13
  checkPacket("75 65 0C 05 05 11 01 01 01 04 1A", gx3::encodeStreamControl(gx3::MipFunction::kApply, ahrs, true));
  checkPacket("75 65 0C 05 05 11 01 01 00 03 19", gx3::encodeStreamControl(gx3::MipFunction::kApply, ahrs, false));
  checkPacket("75 65 0C 05 05 11 01 02 01 05 1C", gx3::encodeStreamControl(gx3::MipFunction::kApply, gps, true));
  checkPacket("75 65 0C 05 05 11 01 02 00 04 1B", gx3::encodeStreamControl(gx3::MipFunction::kApply, gps, false));
}

TEST(MipCommands, MessageFormats) {
  const gx3::FormatEntry accel_gyro_time[] = {{0x04, 10}, {0x05, 10}, {0x0E, 10}};
  checkPacket("75 65 0C 0D 0D 08 01 03 04 00 0A 05 00 0A 0E 00 0A 41 95",
              gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kApply, accel_gyro_time));  // G15
  const gx3::FormatEntry accel_gyro[] = {{0x04, 10}, {0x05, 10}};
  checkPacket("75 65 0C 0A 0A 08 01 02 04 00 0A 05 00 0A 22 A0",
              gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kApply, accel_gyro));  // G16
  checkPacket("75 65 0C 04 04 08 02 00 F8 F3",
              gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kRead, {}));  // G17
  const gx3::FormatEntry ecef[] = {{0x04, 4}, {0x06, 4}};
  checkPacket("75 65 0C 0A 0A 09 01 02 04 00 04 06 00 04 18 8E",
              gx3::encodeMessageFormat(gx3::Gx3Stream::kGps, gx3::MipFunction::kApply, ecef));  // G18
  const gx3::FormatEntry llh_ned[] = {{0x03, 4}, {0x05, 4}};
  checkPacket("75 65 0C 0A 0A 09 01 02 03 00 04 05 00 04 16 85",
              gx3::encodeMessageFormat(gx3::Gx3Stream::kGps, gx3::MipFunction::kApply, llh_ned));  // G19
}

TEST(MipCommands, SavingBothFormatsInOnePacket) {
  // G21: two command fields in one packet, built field by field.
  gx3::MipPacketBuilder g21(gx3::kSet3dm);
  gx3::BeWriter& w1 = g21.beginField(gx3::kCmdAhrsMessageFormat);
  w1.u8(3);
  w1.u8(0);
  gx3::BeWriter& w2 = g21.beginField(gx3::kCmdGpsMessageFormat);
  w2.u8(3);
  w2.u8(0);
  CHECK(g21.finish());
  checkPacket("75 65 0C 08 04 08 03 00 04 09 03 00 0D 2E", g21.packet());
}

TEST(MipCommands, PollsAndRates) {
  checkPacket("75 65 0C 04 04 01 00 00 EF DA", gx3::encodePoll(gx3::Gx3Stream::kAhrs, false, {}));  // G22
  const std::uint8_t gyro_accel[] = {0x02, 0x01};
  checkPacket("75 65 0C 0A 0A 01 00 02 02 00 00 01 00 00 00 0F",
              gx3::encodePoll(gx3::Gx3Stream::kAhrs, false, gyro_accel));  // G22, given format
  checkPacket("75 65 0C 04 04 02 00 00 F0 DD", gx3::encodePoll(gx3::Gx3Stream::kGps, false, {}));  // G23
  const std::uint8_t llh_ecef[] = {0x03, 0x04};
  checkPacket("75 65 0C 0A 0A 02 00 02 03 00 00 04 00 00 05 27",
              gx3::encodePoll(gx3::Gx3Stream::kGps, false, llh_ecef));  // G23, given format
  checkPacket("75 65 0C 02 02 06 F0 F7", gx3::encodeGetAhrsBaseRate());  // G24
  checkPacket("75 65 0C 02 02 07 F1 F8", gx3::encodeGetGpsBaseRate());   // G25
}

TEST(MipCommands, SettingsAndSystem) {
  checkPacket("75 65 0C 03 03 30 03 1F 45", gx3::encodeStartupSettings(gx3::MipFunction::kSave));  // G26
  checkPacket("75 65 0C 07 07 40 01 00 01 C2 00 F8 DA", gx3::encodeUartBaud(gx3::MipFunction::kApply, 115200));  // G27
  checkPacket("75 65 7F 04 04 10 01 02 74 BD", gx3::encodeCommunicationMode(gx3::MipFunction::kApply, 2));  // G28
  checkPacket("75 65 0C 05 05 64 18 51 01 BE 4B", gx3::encodeDeviceStatus(gx3::kGx335ModelNumber, 1));      // G29
  checkPacket("75 65 0C 04 04 34 01 00 23 75", gx3::encodeGpsDynamicsMode(gx3::MipFunction::kApply, 0));    // G30
  // G31: the p. 49 example sends an accel/gyro filter width of 14 (0x0E); the table's default is 15.
  gx3::SignalConditioning g31{};
  g31.accel_gyro_filter_width = 14;
  checkPacket("75 65 0C 10 10 35 01 00 0A 00 03 0E 11 00 0A 00 0A 01 00 00 7D B7",
              gx3::encodeSignalConditioning(gx3::MipFunction::kApply, g31));
  checkPacket("75 65 0C 08 08 36 01 01 00 00 00 00 2E 58", gx3::encodeAhrsTimestamp(gx3::MipFunction::kApply, 1, 0));  // G32
  checkPacket("75 65 0C 04 04 39 27 10 5E E0", gx3::encodeCaptureGyroBias(10'000));  // G33
}

TEST(MipCommands, AFormatTooLargeForOnePacketIsRefused) {
  gx3::FormatEntry many[gx3::kMaxFormatEntries + 1] = {};
  CHECK_FALSE(gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kApply, many).ok());
  CHECK(gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kApply,
                                 std::span<const gx3::FormatEntry>(many, gx3::kMaxFormatEntries)).ok());
}

TEST(MipCommands, TheBuilderRefusesAPayloadOver255Bytes) {
  gx3::MipPacketBuilder b(0x80);
  for (int i = 0; i < 20; ++i) {
    gx3::BeWriter& w = b.beginField(0x04);
    for (int k = 0; k < 3; ++k) w.f32(1.0f);  // 14 bytes each: 18 fit in 255, 20 do not
  }
  CHECK_FALSE(b.finish());
  CHECK_FALSE(b.packet().ok());
}

TEST(MipCommands, EveryEncodedPacketFramesBack) {
  const gx3::MipPacket packets[] = {gx3::encodePing(), gx3::encodeGetDeviceInfo(),
                                    gx3::encodeUartBaud(gx3::MipFunction::kApply, 921600),
                                    gx3::encodeCommunicationMode(gx3::MipFunction::kRead, 0)};
  for (const gx3::MipPacket& p : packets) {
    const auto f = irbnav::test::framed(toBytes(p));
    CHECK_EQUAL(1u, f.size());
  }
}
