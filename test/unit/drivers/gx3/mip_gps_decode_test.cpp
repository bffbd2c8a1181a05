// GPS data set 0x81 against docs/mip-protocol.md §2.5 and §8.2 (the constructed LLH vector, which
// SDK2 decoded back, §5.4), and round trips of every field layout through the packet builder.
#include "irbnav/drivers/gx3/mip_gps_decode.hpp"

#include <limits>

#include "mip_test_util.hpp"

#include "CppUTest/TestHarness.h"

namespace gx3 = irbnav::drivers::gx3;
using irbnav::test::Bytes;
using irbnav::test::hex;
using irbnav::test::toBytes;
using irbnav::test::view;

namespace {
// A GPS packet holding LLH (valid flags `llh_valid`), NED velocity, GPS time, fix info.
Bytes navPacket(double lat_deg, std::uint16_t llh_valid, double tow_s = 345600.25, std::uint8_t fix_type = 0) {
  gx3::MipPacketBuilder b(gx3::kDataSetGps);
  gx3::BeWriter& llh = b.beginField(gx3::kFieldGpsLlh);
  llh.f64(lat_deg);
  llh.f64(7.25);
  llh.f64(300.0);
  llh.f64(250.0);
  llh.f32(1.5f);
  llh.f32(3.0f);
  llh.u16(llh_valid);
  gx3::BeWriter& vel = b.beginField(gx3::kFieldGpsNedVelocity);
  for (float v : {1.0f, -2.0f, 0.5f, 2.29f, 2.23f, 333.0f, 0.2f, 5.0f}) vel.f32(v);
  vel.u16(0x3F);
  gx3::BeWriter& t = b.beginField(gx3::kFieldGpsTime);
  t.f64(tow_s);
  t.u16(1800);
  t.u16(0x03);
  gx3::BeWriter& fix = b.beginField(gx3::kFieldGpsFixInfo);
  fix.u8(fix_type);
  fix.u8(9);
  fix.u16(0);
  fix.u16(0x03);
  b.finish();
  return toBytes(b.packet());
}
}  // namespace

TEST_GROUP(MipGpsDecode){};

TEST(MipGpsDecode, ConstructedLlhVector) {
  const Bytes v = hex(
      "75 65 81 2C 2C 03 40 47 C0 00 00 00 00 00 C0 5E 90 00 00 00 00 00 40 59 20 00 00 00 00 00 40 5E 10 00 00 00"
      " 00 00 40 20 00 00 40 80 00 00 00 1F 51 A1");
  CHECK_EQUAL(1u, irbnav::test::framed(v).size());
  gx3::GpsPacket p;
  CHECK(gx3::decodeGps(view(v), p) == gx3::DataDecodeStatus::kOk);
  CHECK_EQUAL(gx3::kHasLlh, p.fields);
  DOUBLES_EQUAL(47.5, p.llh.lat_deg, 0.0);
  DOUBLES_EQUAL(-122.25, p.llh.lon_deg, 0.0);
  DOUBLES_EQUAL(100.5, p.llh.h_ellipsoid_m, 0.0);
  DOUBLES_EQUAL(120.25, p.llh.h_msl_m, 0.0);
  CHECK_EQUAL(2.5f, p.llh.horizontal_accuracy_m);
  CHECK_EQUAL(4.0f, p.llh.vertical_accuracy_m);
  CHECK_EQUAL(0x1Fu, p.llh.valid);
  irbnav::hal::GnssFix f;
  CHECK(gx3::toGnssFix(p, 5, 7, f));
  CHECK_EQUAL(5, f.t_meas_us);
  CHECK_EQUAL(7, f.t_rx_us);
  CHECK_EQUAL(irbnav::hal::kGnssValidLatLon | irbnav::hal::kGnssValidEllipsoidHeight | irbnav::hal::kGnssValidMslHeight |
                  irbnav::hal::kGnssValidHorizontalAccuracy | irbnav::hal::kGnssValidVerticalAccuracy,
              f.valid);
}

TEST(MipGpsDecode, AFixCombinesPositionVelocityTimeAndFixInfo) {
  const Bytes v = navPacket(45.0625, 0x1F);
  gx3::GpsPacket p;
  CHECK(gx3::decodeGps(view(v), p) == gx3::DataDecodeStatus::kOk);
  irbnav::hal::GnssFix f;
  CHECK(gx3::toGnssFix(p, 0, 0, f));
  DOUBLES_EQUAL(45.0625, f.lat_deg, 0.0);
  DOUBLES_EQUAL(-2.0, f.v_ned_mps[1], 0.0);
  DOUBLES_EQUAL(0.2, f.speed_accuracy_mps, 1e-7);
  CHECK(f.fix_type == irbnav::hal::GnssFixType::k3d);
  CHECK_EQUAL(9u, f.sv_count);
  DOUBLES_EQUAL(345600.25, f.time_of_week_s, 0.0);
  CHECK_EQUAL(1800u, f.week);
  CHECK(f.valid & irbnav::hal::kGnssValidVelocity);
  CHECK(f.valid & irbnav::hal::kGnssValidWeek);
}

TEST(MipGpsDecode, NoFixWithoutAValidLatitudeAndLongitude) {
  const Bytes v = navPacket(0.0, 0x00);
  gx3::GpsPacket p;
  CHECK(gx3::decodeGps(view(v), p) == gx3::DataDecodeStatus::kOk);
  irbnav::hal::GnssFix f;
  CHECK_FALSE(gx3::toGnssFix(p, 0, 0, f));
}

TEST(MipGpsDecode, ValuesOutsideTheirRangeRejectThePacket) {
  gx3::GpsPacket p;
  CHECK(gx3::decodeGps(view(navPacket(91.0, 0x01)), p) == gx3::DataDecodeStatus::kOutOfRange);
  CHECK(gx3::decodeGps(view(navPacket(91.0, 0x00)), p) == gx3::DataDecodeStatus::kOk);  // not claimed valid
  CHECK(gx3::decodeGps(view(navPacket(45.0, 0x01, 604800.0)), p) == gx3::DataDecodeStatus::kOutOfRange);
  CHECK(gx3::decodeGps(view(navPacket(45.0, 0x01, 345600.0, 5)), p) == gx3::DataDecodeStatus::kOutOfRange);
  CHECK(gx3::decodeGps(view(navPacket(std::numeric_limits<double>::quiet_NaN(), 0x00)), p) ==
        gx3::DataDecodeStatus::kNonFinite);
}

TEST(MipGpsDecode, EveryOtherFieldLayout) {
  gx3::MipPacketBuilder b(gx3::kDataSetGps);
  gx3::BeWriter& ecef = b.beginField(gx3::kFieldGpsEcefPosition);
  ecef.f64(4.0e6);
  ecef.f64(-1.0e6);
  ecef.f64(4.8e6);
  ecef.f32(2.0f);
  ecef.u16(3);
  gx3::BeWriter& ev = b.beginField(gx3::kFieldGpsEcefVelocity);
  for (float f : {0.1f, 0.2f, 0.3f, 0.05f}) ev.f32(f);
  ev.u16(3);
  gx3::BeWriter& dop = b.beginField(gx3::kFieldGpsDop);
  for (float f : {1.1f, 1.2f, 1.3f, 1.4f, 1.5f, 1.6f, 1.7f}) dop.f32(f);
  dop.u16(0x7F);
  gx3::BeWriter& utc = b.beginField(gx3::kFieldGpsUtcTime);
  utc.u16(2026);
  for (std::uint8_t x : {12, 13, 12, 34, 56}) utc.u8(x);
  utc.u32(789);
  utc.u16(3);
  gx3::BeWriter& clk = b.beginField(gx3::kFieldGpsClockInfo);
  clk.f64(1e-3);
  clk.f64(2e-9);
  clk.f64(3e-8);
  clk.u16(7);
  gx3::BeWriter& hw = b.beginField(gx3::kFieldGpsHardwareStatus);
  hw.u8(1);
  hw.u8(4);
  hw.u8(1);
  hw.u16(7);
  b.beginField(0x01).u8('$');  // wrapped NMEA: not decoded, skipped by length
  CHECK(b.finish());
  const Bytes v = toBytes(b.packet());
  gx3::GpsPacket p;
  CHECK(gx3::decodeGps(view(v), p) == gx3::DataDecodeStatus::kOk);
  CHECK_EQUAL(gx3::kHasEcefPosition | gx3::kHasEcefVelocity | gx3::kHasDop | gx3::kHasUtcTime | gx3::kHasClockInfo |
                  gx3::kHasHardwareStatus,
              p.fields);
  DOUBLES_EQUAL(-1.0e6, p.ecef_position.p_m[1], 0.0);
  CHECK_EQUAL(0.3f, p.ecef_velocity.v_mps[2]);
  CHECK_EQUAL(1.7f, p.dop.edop);
  CHECK_EQUAL(2026u, p.utc.year);
  CHECK_EQUAL(56u, p.utc.second);
  CHECK_EQUAL(789u, p.utc.millisecond);
  DOUBLES_EQUAL(2e-9, p.clock.drift_sps, 0.0);
  CHECK_EQUAL(4u, p.hardware.antenna_state);
  CHECK_EQUAL(1u, p.unknown_fields);
}

TEST(MipGpsDecode, SvInfoSignedAngles) {
  gx3::MipPacketBuilder b(gx3::kDataSetGps);
  gx3::BeWriter& sv = b.beginField(gx3::kFieldGpsSvInfo);
  sv.u8(3);
  sv.u8(17);
  sv.u16(42);
  sv.s16(-120);
  sv.s16(35);
  sv.u16(3);
  sv.u16(0x7B);
  CHECK(b.finish());
  const Bytes v = toBytes(b.packet());
  gx3::GpsPacket p;
  CHECK(gx3::decodeGps(view(v), p) == gx3::DataDecodeStatus::kOk);
  CHECK_EQUAL(17u, p.sv.sv_id);
  CHECK_EQUAL(-120, p.sv.azimuth_deg);
  CHECK_EQUAL(35, p.sv.elevation_deg);
}

TEST(MipGpsDecode, AKnownFieldWithTheWrongLengthIsMalformed) {
  gx3::MipPacketBuilder b(gx3::kDataSetGps);
  b.beginField(gx3::kFieldGpsFixInfo).u16(0);  // 4 bytes instead of 8
  CHECK(b.finish());
  gx3::GpsPacket p;
  CHECK(gx3::decodeGps(view(toBytes(b.packet())), p) == gx3::DataDecodeStatus::kMalformedField);
  const Bytes ping = hex("75 65 01 02 02 01 E0 C6");
  CHECK(gx3::decodeGps(view(ping), p) == gx3::DataDecodeStatus::kWrongSet);
}
