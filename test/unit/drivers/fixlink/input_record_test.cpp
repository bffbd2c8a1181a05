// The input records (docs/formats.md, "Input records"): a sample's and a fix's every value back bit for bit,
// the fields at their offsets, and what is not a record refused with the output untouched.
#include "irbnav/drivers/fixlink/input_record.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "CppUTest/TestHarness.h"

namespace fl = irbnav::drivers::fixlink;
namespace hal = irbnav::hal;

TEST_GROUP(InputRecord){};

TEST(InputRecord, ARateSampleComesBackBitForBit) {
  hal::ImuSample s;
  s.t_meas_us = 123'456'789;
  s.t_rx_us = 123'460'001;
  s.flags = 0x0102;
  s.f_b_mps2 = {0.1 + 0.2, -9.80665, 1e-300};
  s.omega_b_radps = {3.0e-3, -1.0 / 3.0, 7.25};
  std::array<std::uint8_t, fl::kImuRecordBytes> b{};
  fl::encodeImuRecord(s, b);
  MEMCMP_EQUAL("IRBI", b.data(), 4);
  CHECK_EQUAL(1, b[4]);
  CHECK_EQUAL(0, b[5]);
  CHECK_EQUAL(0x02, b[6]);
  CHECK_EQUAL(0x15, b[8]);  // 123456789 = 0x075BCD15
  hal::ImuSample d;
  CHECK_TRUE(fl::decodeImuRecord(b, d));
  CHECK_EQUAL(s.t_meas_us, d.t_meas_us);
  CHECK_EQUAL(s.t_rx_us, d.t_rx_us);
  CHECK_EQUAL(s.flags, d.flags);
  CHECK_TRUE(d.kind == hal::ImuKind::kRate);
  CHECK_EQUAL(0, std::memcmp(s.f_b_mps2.data(), d.f_b_mps2.data(), sizeof s.f_b_mps2));
  CHECK_EQUAL(0, std::memcmp(s.omega_b_radps.data(), d.omega_b_radps.data(), sizeof s.omega_b_radps));
}

TEST(InputRecord, AnIncrementKeepsItsInterval) {
  hal::ImuSample s;
  s.kind = hal::ImuKind::kIncrement;
  s.t_meas_us = 10'000;
  s.dt_us = 5'000;
  s.dv_b_mps = {0.05, 0.0, 0.049};
  s.dtheta_b_rad = {1e-4, 2e-4, -3e-4};
  std::array<std::uint8_t, fl::kImuRecordBytes> b{};
  fl::encodeImuRecord(s, b);
  hal::ImuSample d;
  CHECK_TRUE(fl::decodeImuRecord(b, d));
  CHECK_TRUE(d.kind == hal::ImuKind::kIncrement);
  CHECK_EQUAL(5'000, d.dt_us);
  CHECK_EQUAL(0, std::memcmp(s.dv_b_mps.data(), d.dv_b_mps.data(), sizeof s.dv_b_mps));
  CHECK_EQUAL(0, std::memcmp(s.dtheta_b_rad.data(), d.dtheta_b_rad.data(), sizeof s.dtheta_b_rad));
}

TEST(InputRecord, AFixComesBackBitForBit) {
  hal::AbsoluteFix f;
  f.t_meas_us = 5'000'000;
  f.t_rx_us = 7'000'123;
  f.p_n_m = {1.0 / 7.0, -2.5, 0.9};
  f.q_nb = {0.5, 0.5, -0.5, 0.5};
  f.has_attitude = true;
  f.sigma_pos_m = 0.3;
  f.sigma_att_rad = 0.0174533;
  f.sequence = 41;
  std::array<std::uint8_t, fl::kFixRecordBytes> b{};
  fl::encodeFixRecord(f, b);
  MEMCMP_EQUAL("IRBF", b.data(), 4);
  CHECK_EQUAL(1, b[5]);
  CHECK_EQUAL(41, b[96]);
  hal::AbsoluteFix d;
  CHECK_TRUE(fl::decodeFixRecord(b, d));
  CHECK_EQUAL(f.t_meas_us, d.t_meas_us);
  CHECK_EQUAL(f.t_rx_us, d.t_rx_us);
  CHECK_TRUE(d.has_attitude);
  CHECK_EQUAL(0, std::memcmp(f.p_n_m.data(), d.p_n_m.data(), sizeof f.p_n_m));
  CHECK_EQUAL(0, std::memcmp(f.q_nb.data(), d.q_nb.data(), sizeof f.q_nb));
  CHECK_EQUAL(f.sigma_pos_m, d.sigma_pos_m);
  CHECK_EQUAL(f.sigma_att_rad, d.sigma_att_rad);
  CHECK_EQUAL(41u, d.sequence);
}

TEST(InputRecord, WhatIsNotARecordIsRefusedUntouched) {
  hal::ImuSample sample;  // plausible: only the flipped bytes make these not records
  sample.t_meas_us = 10'000;
  hal::AbsoluteFix plausible;
  plausible.t_meas_us = 10'000;
  plausible.t_rx_us = 20'000;
  std::array<std::uint8_t, fl::kImuRecordBytes> imu{};
  fl::encodeImuRecord(sample, imu);
  std::array<std::uint8_t, fl::kFixRecordBytes> fix{};
  fl::encodeFixRecord(plausible, fix);
  hal::ImuSample s;
  s.t_meas_us = 99;
  hal::AbsoluteFix f;
  f.sequence = 99;
  CHECK_FALSE(fl::decodeImuRecord(std::span<const std::uint8_t>(imu.data(), 79), s));
  CHECK_FALSE(fl::decodeImuRecord(fix, s));
  CHECK_FALSE(fl::decodeFixRecord(imu, f));
  for (std::size_t at : {0u, 4u, 5u}) {
    auto c = imu;
    c[at] ^= 0x40;
    CHECK_FALSE(fl::decodeImuRecord(c, s));
  }
  for (std::size_t at : {0u, 4u, 5u, 6u, 7u, 100u}) {
    auto c = fix;
    c[at] ^= 0x40;
    CHECK_FALSE(fl::decodeFixRecord(c, f));
  }
  CHECK_EQUAL(99, s.t_meas_us);
  CHECK_EQUAL(99u, f.sequence);
  CHECK_TRUE(fl::decodeImuRecord(imu, s));
  CHECK_TRUE(fl::decodeFixRecord(fix, f));
}

TEST(InputRecord, ImplausibleValuesAreRefused) {
  hal::ImuSample good;
  good.t_meas_us = 1'000;
  good.f_b_mps2 = {0.0, 0.0, 9.8};
  hal::AbsoluteFix fix;
  fix.t_meas_us = 1'000;
  fix.t_rx_us = 2'000;
  fix.has_attitude = true;
  fix.sigma_pos_m = 0.3;
  std::array<std::uint8_t, fl::kImuRecordBytes> b{};
  std::array<std::uint8_t, fl::kFixRecordBytes> c{};
  hal::ImuSample s;
  hal::AbsoluteFix f;
  fl::encodeImuRecord(good, b);
  CHECK_TRUE(fl::decodeImuRecord(b, s));
  fl::encodeFixRecord(fix, c);
  CHECK_TRUE(fl::decodeFixRecord(c, f));
  auto imuRefused = [&](hal::ImuSample bad) {
    fl::encodeImuRecord(bad, b);
    return !fl::decodeImuRecord(b, s);
  };
  auto fixRefused = [&](hal::AbsoluteFix bad) {
    fl::encodeFixRecord(bad, c);
    return !fl::decodeFixRecord(c, f);
  };
  hal::ImuSample x = good;
  x.f_b_mps2[0] = std::nan("");
  CHECK_TRUE(imuRefused(x));
  x = good;
  x.omega_b_radps[2] = 1e300;
  CHECK_TRUE(imuRefused(x));
  x = good;
  x.t_meas_us = INT64_MAX;
  CHECK_TRUE(imuRefused(x));
  hal::AbsoluteFix y = fix;
  y.p_n_m[0] = 1e300;
  CHECK_TRUE(fixRefused(y));
  y = fix;
  y.sigma_pos_m = -0.3;
  CHECK_TRUE(fixRefused(y));
  y = fix;
  y.sigma_att_rad = 1e160;
  CHECK_TRUE(fixRefused(y));
  y = fix;
  y.t_rx_us = INT64_MAX;
  CHECK_TRUE(fixRefused(y));
  y = fix;
  y.q_nb[0] = std::nan("");
  CHECK_TRUE(fixRefused(y));
}
