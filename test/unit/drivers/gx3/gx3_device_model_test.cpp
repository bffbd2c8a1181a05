// The emulator's device side answers the golden commands of docs/mip-protocol.md §8.2 with the
// golden replies byte for byte, NACKs what the DCP says it refuses, and streams at the configured rates.
#include "irbnav/drivers/gx3/gx3_device_model.hpp"

#include "emulated_gx3_port.hpp"
#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"
#include "mip_test_util.hpp"

#include "CppUTest/TestHarness.h"

namespace gx3 = irbnav::drivers::gx3;
using irbnav::test::Bytes;
using irbnav::test::hex;
using irbnav::test::toHex;

namespace {

struct Counter final : gx3::Gx3Listener {
  std::vector<irbnav::hal::ImuSample> imu;
  std::vector<irbnav::hal::GnssFix> gnss;
  std::size_t ahrs = 0, gps = 0;
  void onImu(const irbnav::hal::ImuSample& s) override { imu.push_back(s); }
  void onGnss(const irbnav::hal::GnssFix& f) override { gnss.push_back(f); }
  void onAhrs(const gx3::AhrsPacket&, irbnav::hal::TimeUs, const gx3::MipPacketView&) override { ++ahrs; }
  void onGps(const gx3::GpsPacket&, irbnav::hal::TimeUs, const gx3::MipPacketView&) override { ++gps; }
};

Bytes drain(gx3::Gx3DeviceModel& m) {
  Bytes out(m.outputQueued());
  out.resize(m.takeOutput(out));
  return out;
}

}  // namespace

TEST_GROUP(Gx3DeviceModel) {
  irbnav::test::StillSource source;
};

TEST(Gx3DeviceModel, AnswersTheGoldenCommandsWithTheGoldenReplies) {
  gx3::Gx3DeviceModel m(source);
  const char* pairs[][2] = {
      {"75 65 01 02 02 01 E0 C6", "75 65 01 04 04 F1 01 00 D5 6A"},                                   // G1/G2
      {"75 65 01 02 02 02 E1 C7", "75 65 01 04 04 F1 02 00 D6 6C"},                                   // G3
      {"75 65 01 02 02 06 E5 CB", "75 65 01 04 04 F1 06 00 DA 74"},                                   // G4
      {"75 65 01 02 02 05 E4 CA", "75 65 01 0A 04 F1 05 00 06 83 00 00 00 00 68 7D"},                 // G7
      {"75 65 01 02 02 7E 5D 43", "75 65 01 04 04 F1 7E 00 52 64"},                                   // G8
      {"75 65 0C 0A 05 11 01 01 00 05 11 01 02 00 21 C3", "75 65 0C 08 04 F1 11 00 04 F1 11 00 FA B5"},  // G12
      {"75 65 0C 05 05 11 01 01 01 04 1A", "75 65 0C 04 04 F1 11 00 F0 CC"},                          // G14
      {"75 65 0C 0D 0D 08 01 03 04 00 0A 05 00 0A 0E 00 0A 41 95", "75 65 0C 04 04 F1 08 00 E7 BA"},  // G15
      {"75 65 0C 0A 0A 09 01 02 04 00 04 06 00 04 18 8E", "75 65 0C 04 04 F1 09 00 E8 BC"},           // G18
      {"75 65 0C 08 04 08 03 00 04 09 03 00 0D 2E", "75 65 0C 08 04 F1 08 00 04 F1 09 00 E9 6F"},     // G21 (E3)
      {"75 65 0C 02 02 06 F0 F7", "75 65 0C 08 04 F1 06 00 04 83 03 E8 5B F5"},                       // G24
      {"75 65 0C 02 02 07 F1 F8", "75 65 0C 08 04 F1 07 00 04 84 00 04 76 14"},                       // G25
      {"75 65 0C 03 03 30 03 1F 45", "75 65 0C 04 04 F1 30 00 0F 0A"},                                // G26
      {"75 65 0C 07 07 40 01 00 01 C2 00 F8 DA", "75 65 0C 04 04 F1 40 00 1F 2A"},                    // G27
      {"75 65 0C 04 04 34 01 00 23 75", "75 65 0C 04 04 F1 34 00 13 12"},                             // G30
      {"75 65 0C 10 10 35 01 00 0A 00 03 0E 11 00 0A 00 0A 01 00 00 7D B7", "75 65 0C 04 04 F1 35 00 14 14"},  // G31
      {"75 65 0C 08 08 36 01 01 00 00 00 00 2E 58", "75 65 0C 04 04 F1 36 00 15 16"},                 // G32
      {"75 65 0C 04 04 55 00 00 43 D6", "75 65 0C 04 04 F1 55 01 35 55"},  // unknown command → the NACK vector
  };
  for (const auto& p : pairs) {
    m.receive(hex(p[0]), 0);
    STRCMP_EQUAL(toHex(hex(p[1])).c_str(), toHex(drain(m)).c_str());
  }
  CHECK_EQUAL(115200u, m.takePendingBaud());  // G27 asked for 115200
}

TEST(Gx3DeviceModel, RefusesWhatTheDcpSaysTheDeviceRefuses) {
  gx3::Gx3DeviceModel m(source);
  auto nackOf = [&](const gx3::MipPacket& p) {
    m.receive(p.bytes(), 0);
    const Bytes out = drain(m);
    gx3::CommandReplies r;
    CHECK(gx3::decodeReplies(irbnav::test::view(out), r) == gx3::ReplyDecodeStatus::kOk);
    return r.acks[0].code;
  };
  const gx3::FormatEntry unknown[] = {{0x04, 10}, {0x7A, 10}};
  CHECK_EQUAL(3, nackOf(gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kApply, unknown)));
  const gx3::FormatEntry zero[] = {{0x04, 0}};
  CHECK_EQUAL(3, nackOf(gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kApply, zero)));
  const gx3::FormatEntry dtheta_fast[] = {{0x07, 1}, {0x08, 1}};  // orientation rate is 100 Hz by default
  CHECK_EQUAL(3, nackOf(gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kApply, dtheta_fast)));
  CHECK_EQUAL(3, nackOf(gx3::encodeUartBaud(gx3::MipFunction::kApply, 57600)));
  CHECK_EQUAL(3, nackOf(gx3::encodeDeviceStatus(0x1854, 1)));  // a GX3-45's model number
  CHECK_EQUAL(3, nackOf(gx3::encodeCommunicationMode(gx3::MipFunction::kApply, 2)));  // emulator: MIP only
  // The format was left as it was: the whole command is refused (docs/mip-protocol.md §2.2).
  CHECK_EQUAL(3u, m.ahrsFormat().size());
  CHECK_EQUAL(0u, m.takePendingBaud());
}

TEST(Gx3DeviceModel, StreamsAtTheConfiguredRatesWithDeviceTicks) {
  gx3::Gx3DeviceModel m(source);
  const gx3::FormatEntry f[] = {{0x04, 10}, {0x05, 10}, {0x06, 20}, {0x0E, 10}};
  m.receive(gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kApply, f).bytes(), 0);
  drain(m);
  gx3::Gx3StreamDecoder d;
  Counter c;
  for (irbnav::hal::TimeUs t = 0; t <= 1'000'000; t += 7'000) {
    m.advance(t);
    const Bytes out = drain(m);
    d.feed(out, t, c);
  }
  m.advance(1'000'000);
  d.feed(drain(m), 1'000'000, c);
  CHECK_EQUAL(101u, c.ahrs);   // 100 Hz over [0, 1 s]
  CHECK_EQUAL(2u, c.gps);      // the default GPS format: decimation 4 of 4 Hz = 1 Hz, at 0 and 1 s
  CHECK_EQUAL(101u, c.imu.size());
  CHECK_EQUAL(2u, c.gnss.size());
  CHECK_EQUAL(0u, d.framing().checksum_failures);
  CHECK_EQUAL(0u, d.counters().ahrs_gaps);
  CHECK_EQUAL(1'000'000, c.imu.back().t_meas_us - c.imu.front().t_meas_us);
  DOUBLES_EQUAL(-9.80665, c.imu[3].f_b_mps2[2], 1e-6);
  DOUBLES_EQUAL(45.0625, c.gnss[0].lat_deg, 0.0);
}

TEST(Gx3DeviceModel, IdleStopsAndResumeRestartsTheStreams) {
  gx3::Gx3DeviceModel m(source);
  m.receive(gx3::encodeSetIdle().bytes(), 0);
  drain(m);
  m.advance(500'000);
  CHECK_EQUAL(0u, m.outputQueued());
  CHECK(m.nextDataUs() < 0);
  m.receive(gx3::encodeResume().bytes(), 500'000);
  drain(m);
  m.advance(600'000);
  CHECK(m.outputQueued() > 0);
}

TEST(Gx3DeviceModel, APollAnswersWithAnAckThenOneDataPacket) {
  gx3::Gx3DeviceModel m(source);
  m.receive(gx3::encodeSetIdle().bytes(), 0);
  drain(m);
  const std::uint8_t d[] = {0x04, 0x0E};
  m.receive(gx3::encodePoll(gx3::Gx3Stream::kAhrs, false, d).bytes(), 160);
  gx3::Gx3StreamDecoder dec;
  Counter c;
  dec.feed(drain(m), 160, c);
  CHECK_EQUAL(1u, dec.counters().reply_packets);
  CHECK_EQUAL(1u, c.ahrs);
  CHECK_EQUAL(0u, c.imu.size());  // accel without gyro is no IMU sample
}

TEST(Gx3DeviceModel, FaultsAreInjectedAsRequested) {
  gx3::Gx3DeviceModel m(source);
  gx3::Gx3Faults f;
  f.corrupt_every_nth_packet = 10;
  f.stall_at_us = 400'000;
  f.stall_for_us = 100'000;
  m.setFaults(f);
  gx3::Gx3StreamDecoder d;
  Counter c;
  for (irbnav::hal::TimeUs t = 0; t <= 1'000'000; t += 10'000) {
    m.advance(t);
    d.feed(drain(m), t, c);
  }
  CHECK(m.counters().packets_corrupted > 0);
  CHECK_EQUAL(m.counters().packets_corrupted, d.framing().checksum_failures);
  CHECK(d.counters().ahrs_gaps >= 1);  // the stall shows as a gap in device time

  gx3::Gx3DeviceModel dropper(source);
  gx3::Gx3Faults drop;
  drop.drop_every_nth_byte = 97;
  dropper.setFaults(drop);
  gx3::Gx3StreamDecoder d2;
  for (irbnav::hal::TimeUs t = 0; t <= 1'000'000; t += 10'000) {
    dropper.advance(t);
    d2.feed(drain(dropper), t, c);
  }
  CHECK(dropper.counters().bytes_dropped > 0);
  CHECK(d2.framing().checksum_failures + d2.framing().bytes_skipped > 0);
  CHECK(d2.framing().packets > 50u);  // the stream recovers after every dropped byte
}
