// AHRS decode against docs/mip-protocol.md §8.2 (golden and constructed vectors) and §5 (the first
// data packet of the real capture, decoded by SDK2 and an independent parser).
#include "irbnav/drivers/gx3/mip_ahrs_decode.hpp"
#include "irbnav/drivers/gx3/mip_packet_builder.hpp"

#include <cstdio>
#include <utility>
#include <vector>

#include "mip_test_util.hpp"
#include "shared_capture.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::drivers::gx3::AhrsDecodeStatus;
using irbnav::drivers::gx3::AhrsPacket;
using irbnav::drivers::gx3::MipPacketView;
using irbnav::drivers::gx3::MipParser;
using irbnav::test::Bytes;
using irbnav::test::framed;
using irbnav::test::view;

namespace {

Bytes withChecksum(Bytes b) {
  const std::uint16_t s = irbnav::drivers::gx3::mipChecksum(std::span<const std::uint8_t>(b));
  b.push_back(static_cast<std::uint8_t>(s >> 8));
  b.push_back(static_cast<std::uint8_t>(s & 0xFF));
  return b;
}

}  // namespace

TEST_GROUP(MipAhrsDecode){};

TEST(MipAhrsDecode, ScaledAccelGoldenVector) {
  // G10: scaled accel (1.0, 2.0, -3.0) g.
  const Bytes g10 = {0x75, 0x65, 0x80, 0x0E, 0x0E, 0x04, 0x3F, 0x80, 0x00, 0x00, 0x40, 0x00,
                     0x00, 0x00, 0xC0, 0x40, 0x00, 0x00, 0x79, 0xED};
  CHECK_EQUAL(1u, framed(g10).size());
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(g10), p) == AhrsDecodeStatus::kOk);
  CHECK_EQUAL(irbnav::drivers::gx3::kHasAccel, p.fields);
  CHECK_EQUAL(1.0f, p.accel_g[0]);
  CHECK_EQUAL(2.0f, p.accel_g[1]);
  CHECK_EQUAL(-3.0f, p.accel_g[2]);
}

TEST(MipAhrsDecode, TheDcpsOwnNaNExampleIsRejected) {
  // G34: the GX3-35 DCP's accel example; its third float is a NaN bit pattern (erratum E2).
  const Bytes g34 = {0x75, 0x65, 0x80, 0x0E, 0x0E, 0x04, 0x3E, 0x7A, 0x63, 0xA0, 0xBB, 0x8E,
                     0x3B, 0x29, 0x7F, 0xE5, 0xBF, 0x7F, 0x84, 0xEE};
  CHECK_EQUAL(1u, framed(g34).size());  // framing is fine...
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(g34), p) == AhrsDecodeStatus::kNonFinite);  // ...the value is not
}

TEST(MipAhrsDecode, TimestampAndAccelConstructedVector) {
  // Constructed (§8.2): internal timestamp 62,500 ticks (1.000 s) + accel (0, 0, -1) g.
  const Bytes v = {0x75, 0x65, 0x80, 0x14, 0x06, 0x0E, 0x00, 0x00, 0xF4, 0x24, 0x0E, 0x04, 0x00,
                   0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xBF, 0x80, 0x00, 0x00, 0xEB, 0x01};
  CHECK_EQUAL(1u, framed(v).size());
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(v), p) == AhrsDecodeStatus::kOk);
  CHECK_EQUAL(62'500u, p.timestamp_ticks);
  CHECK_EQUAL(-1.0f, p.accel_g[2]);
}

TEST(MipAhrsDecode, FirstPacketOfTheRealCapture) {
  // G38 (§5.1): shared fields D5/D6 (newer devices) are skipped by length; accel and gyro decoded.
  const Bytes g38 = {0x75, 0x65, 0x80, 0x30, 0x0A, 0xD5, 0x00, 0x00, 0x00, 0x41, 0xD8, 0xBA, 0xE0, 0x40,
                     0x0A, 0xD6, 0x00, 0x00, 0x00, 0x00, 0x00, 0x7A, 0x12, 0x00, 0x0E, 0x04, 0x3C, 0x8E,
                     0xAF, 0x72, 0xBB, 0xDA, 0x68, 0x18, 0xBF, 0x7C, 0x52, 0xE8, 0x0E, 0x05, 0xBB, 0x46,
                     0x9C, 0xCF, 0x39, 0xA3, 0x4C, 0x8B, 0xBB, 0x8B, 0xE1, 0x2F, 0xD7, 0x71};
  CHECK_EQUAL(1u, framed(g38).size());
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(g38), p) == AhrsDecodeStatus::kOk);
  CHECK_EQUAL(2u, p.unknown_fields);
  DOUBLES_EQUAL(0.017417643, p.accel_g[0], 1e-9);
  DOUBLES_EQUAL(-0.0066652410, p.accel_g[1], 1e-9);
  DOUBLES_EQUAL(-0.98564005, p.accel_g[2], 1e-8);
  DOUBLES_EQUAL(-0.0030305868, p.gyro_radps[0], 1e-10);
  DOUBLES_EQUAL(0.00031146812, p.gyro_radps[1], 1e-11);
  DOUBLES_EQUAL(-0.0042687873, p.gyro_radps[2], 1e-10);
  irbnav::hal::ImuSample s;
  CHECK(irbnav::drivers::gx3::toImuSample(p, 1'000, 1'500, 10'000, false, s));
  CHECK(s.kind == irbnav::hal::ImuKind::kRate);
  DOUBLES_EQUAL(-0.98564005 * 9.80665, s.f_b_mps2[2], 1e-6);
  CHECK_EQUAL(1'500, s.t_rx_us);
}

TEST(MipAhrsDecode, AKnownFieldWithTheWrongLengthIsMalformed) {
  // Gyro field 0x05 with 2 floats instead of 3 (len 10): framed fine, rejected by decode.
  const Bytes b = withChecksum({0x75, 0x65, 0x80, 0x0A, 0x0A, 0x05, 0, 0, 0, 0, 0, 0, 0, 0});
  CHECK_EQUAL(1u, framed(b).size());
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(b), p) == AhrsDecodeStatus::kMalformedField);
}

TEST(MipAhrsDecode, IncrementsConvertToSI) {
  // Delta theta (0.01, 0, 0) rad and delta velocity (0, 0, -0.01) g·s over 10 ms.
  Bytes b = {0x75, 0x65, 0x80, 0x1C, 0x0E, 0x07, 0x3C, 0x23, 0xD7, 0x0A, 0, 0, 0, 0, 0, 0, 0, 0,
             0x0E, 0x08, 0, 0, 0, 0, 0, 0, 0, 0, 0xBC, 0x23, 0xD7, 0x0A};
  b = withChecksum(b);
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(b), p) == AhrsDecodeStatus::kOk);
  irbnav::hal::ImuSample s;
  CHECK(irbnav::drivers::gx3::toImuSample(p, 20'000, 20'400, 10'000, true, s));
  CHECK(s.kind == irbnav::hal::ImuKind::kIncrement);
  CHECK_EQUAL(10'000, s.dt_us);
  DOUBLES_EQUAL(0.01, s.dtheta_b_rad[0], 1e-9);
  DOUBLES_EQUAL(-0.01 * 9.80665, s.dv_b_mps[2], 1e-8);
  AhrsPacket none;
  CHECK(!irbnav::drivers::gx3::toImuSample(none, 0, 0, 10'000, true, s));
}

TEST(MipAhrsDecode, OtherSetsAreNotAhrs) {
  const Bytes ping = {0x75, 0x65, 0x01, 0x02, 0x02, 0x01, 0xE0, 0xC6};
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(ping), p) == AhrsDecodeStatus::kWrongSet);
}

TEST(MipAhrsDecode, TheRealCaptureDecodes) {
  Bytes data;
  if (!irbnav::test::readSharedCapture("microstrain/mip_data.bin", "MipAhrsDecode.TheRealCaptureDecodes", data)) return;
  MipParser parser;
  std::size_t ahrs = 0, with_accel = 0, with_gyro = 0, samples = 0, bad = 0;
  parser.feed(std::span<const std::uint8_t>(data), 0, [&](const MipPacketView& v) {
    AhrsPacket p;
    const AhrsDecodeStatus st = irbnav::drivers::gx3::decodeAhrs(v, p);
    if (st == AhrsDecodeStatus::kWrongSet) return;
    ++ahrs;
    if (st != AhrsDecodeStatus::kOk) ++bad;
    with_accel += (p.fields & irbnav::drivers::gx3::kHasAccel) ? 1 : 0;
    with_gyro += (p.fields & irbnav::drivers::gx3::kHasGyro) ? 1 : 0;
    irbnav::hal::ImuSample s;
    samples += irbnav::drivers::gx3::toImuSample(p, 0, 0, 10'000, false, s) ? 1 : 0;
  });
  // §5.1: 7,157 AHRS packets; fields 04 and 05 in 4,473 of them.
  CHECK_EQUAL(7'157u, ahrs);
  CHECK_EQUAL(0u, bad);
  CHECK_EQUAL(4'473u, with_accel);
  CHECK_EQUAL(4'473u, with_gyro);
  CHECK_EQUAL(4'473u, samples);
}

TEST(MipAhrsDecode, GpsCorrelationAndBeaconedTimestampConstructedVector) {
  // Constructed (§8.2, decoded back by SDK2 except 0x0F, which follows the DCP alone: erratum E10).
  const Bytes v = {0x75, 0x65, 0x80, 0x19, 0x0E, 0x12, 0x41, 0x15, 0x18, 0x01, 0x00, 0x00, 0x00, 0x00, 0x07, 0x08,
                   0x00, 0x07, 0x0B, 0x0F, 0x01, 0x00, 0x00, 0x00, 0x0C, 0x1D, 0xCD, 0x65, 0x00, 0x8E, 0x3C};
  CHECK_EQUAL(1u, framed(v).size());
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(v), p) == AhrsDecodeStatus::kOk);
  CHECK_EQUAL(irbnav::drivers::gx3::kHasGpsCorrelation | irbnav::drivers::gx3::kHasBeaconedTimestamp, p.fields);
  DOUBLES_EQUAL(345600.25, p.gps_time.time_of_week_s, 0.0);
  CHECK_EQUAL(1800u, p.gps_time.week);
  CHECK_EQUAL(7u, p.gps_time.flags);
  CHECK_EQUAL(1u, p.beaconed.status);
  CHECK_EQUAL(12u, p.beaconed.seconds);
  CHECK_EQUAL(500'000'000u, p.beaconed.nanoseconds);
}

namespace {
Bytes ahrsPacket(std::initializer_list<std::pair<std::uint8_t, std::vector<float>>> fields) {
  irbnav::drivers::gx3::MipPacketBuilder b(0x80);
  for (const auto& [d, values] : fields) {
    irbnav::drivers::gx3::BeWriter& w = b.beginField(d);
    for (float f : values) w.f32(f);
  }
  b.finish();
  const auto p = b.packet();
  return Bytes(p.bytes().begin(), p.bytes().end());
}
}  // namespace

TEST(MipAhrsDecode, BeaconedNanosecondsMustBeUnderOneSecond) {
  irbnav::drivers::gx3::MipPacketBuilder b(0x80);
  irbnav::drivers::gx3::BeWriter& w = b.beginField(0x0F);
  w.u8(1);
  w.u32(12);
  w.u32(1'000'000'000u);
  CHECK(b.finish());
  const auto pk = b.packet();
  const Bytes v(pk.bytes().begin(), pk.bytes().end());
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(v), p) == AhrsDecodeStatus::kOutOfRange);
}

TEST(MipAhrsDecode, SdkTwosEightByteBeaconedLayoutIsMalformedHere) {
  // E10: SDK2's 0x0F is U32 s + U32 µs (field length 10); the GX3-35 sends 11. Not silently misread.
  irbnav::drivers::gx3::MipPacketBuilder b(0x80);
  irbnav::drivers::gx3::BeWriter& w = b.beginField(0x0F);
  w.u32(12);
  w.u32(500'000);
  CHECK(b.finish());
  const auto pk = b.packet();
  const Bytes v(pk.bytes().begin(), pk.bytes().end());
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(v), p) == AhrsDecodeStatus::kMalformedField);
}

TEST(MipAhrsDecode, StabilisedVectors) {
  const Bytes v = ahrsPacket({{0x10, {0.2f, 0.0f, 0.4f}}, {0x11, {0.0f, 0.0f, -1.0f}}});
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(v), p) == AhrsDecodeStatus::kOk);
  CHECK_EQUAL(0.4f, p.stab_mag_gauss[2]);
  CHECK_EQUAL(-1.0f, p.stab_accel_g[2]);
}

TEST(MipAhrsDecode, AttitudeFromTheQuaternionIsBodyToDeviceFrame) {
  // 90° about z: q = (cos 45°, 0, 0, sin 45°). V_sensor = Q⁻¹ V_earth Q, so Q itself maps body → earth.
  const float c = 0.70710678f;
  const Bytes v = ahrsPacket({{0x0A, {c, 0.0f, 0.0f, c}}});
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(v), p) == AhrsDecodeStatus::kOk);
  irbnav::hal::AttitudeSample a;
  CHECK(irbnav::drivers::gx3::toAttitudeSample(p, 11, 22, a));
  CHECK_EQUAL(11, a.t_meas_us);
  DOUBLES_EQUAL(0.70710678, a.q_nb[0], 1e-7);
  DOUBLES_EQUAL(0.70710678, a.q_nb[3], 1e-7);
}

TEST(MipAhrsDecode, AttitudeFromTheMatrixAgreesWithTheQuaternion) {
  // The same 90° yaw as a matrix M with V_sensor = M · V_earth: M = R_z(90°)ᵀ = [0 1 0; -1 0 0; 0 0 1].
  const Bytes v = ahrsPacket({{0x09, {0, 1, 0, -1, 0, 0, 0, 0, 1}}});
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(v), p) == AhrsDecodeStatus::kOk);
  irbnav::hal::AttitudeSample a;
  CHECK(irbnav::drivers::gx3::toAttitudeSample(p, 0, 0, a));
  DOUBLES_EQUAL(0.70710678, a.q_nb[0], 1e-7);
  DOUBLES_EQUAL(0.0, a.q_nb[1], 1e-12);
  DOUBLES_EQUAL(0.0, a.q_nb[2], 1e-12);
  DOUBLES_EQUAL(0.70710678, a.q_nb[3], 1e-7);
  // Every pivot branch: 180° about x, y and z.
  const std::vector<float> rx = {1, 0, 0, 0, -1, 0, 0, 0, -1}, ry = {-1, 0, 0, 0, 1, 0, 0, 0, -1},
                           rz = {-1, 0, 0, 0, -1, 0, 0, 0, 1};
  const std::vector<float>* ms[] = {&rx, &ry, &rz};
  for (int axis = 0; axis < 3; ++axis) {
    AhrsPacket q;
    CHECK(irbnav::drivers::gx3::decodeAhrs(view(ahrsPacket({{0x09, *ms[axis]}})), q) == AhrsDecodeStatus::kOk);
    CHECK(irbnav::drivers::gx3::toAttitudeSample(q, 0, 0, a));
    DOUBLES_EQUAL(1.0, a.q_nb[1 + axis], 1e-12);
  }
}

TEST(MipAhrsDecode, NoAttitudeFromANonUnitQuaternion) {
  AhrsPacket p;
  CHECK(irbnav::drivers::gx3::decodeAhrs(view(ahrsPacket({{0x0A, {0.5f, 0.0f, 0.0f, 0.0f}}})), p) ==
        AhrsDecodeStatus::kOk);
  irbnav::hal::AttitudeSample a;
  CHECK_FALSE(irbnav::drivers::gx3::toAttitudeSample(p, 0, 0, a));
  AhrsPacket none;
  CHECK_FALSE(irbnav::drivers::gx3::toAttitudeSample(none, 0, 0, a));
}
