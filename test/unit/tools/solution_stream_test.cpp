// The solution stream's JSON lines (docs/formats.md, "Solution stream") and the live run's duration
// figures: every documented field, nulls while initialising, the heading convention, and quantiles that
// land in the right bin.
#include "irbnav/tools/solution_stream.hpp"

#include <cmath>
#include <cstring>

#include <nlohmann/json.hpp>

#include "irbnav/tools/duration_histogram.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::tools::DurationHistogram;
using irbnav::tools::formatSolutionJson;
using irbnav::tools::SolutionMessage;

TEST_GROUP(SolutionStream){};

TEST(SolutionStream, AValidSolutionCarriesEveryDocumentedField) {
  SolutionMessage m;
  m.seq = 42;
  m.t_mono_us = 1'234'567'890;
  m.row.t_us = 12'500'000;
  m.row.position_valid = true;
  m.row.p_n_m = {1.5, -2.25, 0.125};
  m.row.v_n_mps = {0.0, 1.25, 0.0};
  m.row.q_nb = Eigen::Quaterniond::Identity();  // body x along ENU's x: east, a heading of 90° from north
  m.row.fix_age_s = 0.75;
  m.row.r95_m = 0.625;
  m.row.status = "tracking";
  m.fixes_applied = 7;
  m.fixes_rejected = 3;
  m.corrected = true;
  const nlohmann::json j = nlohmann::json::parse(formatSolutionJson(m));
  CHECK_EQUAL(42u, j["seq"].get<std::uint64_t>());
  DOUBLES_EQUAL(12.5, j["t_s"].get<double>(), 1e-12);
  CHECK_EQUAL(1'234'567'890, j["t_mono_us"].get<std::int64_t>());
  STRCMP_EQUAL("tracking", j["status"].get<std::string>().c_str());
  CHECK_TRUE(j["valid"].get<bool>());
  CHECK_EQUAL(-2.25, j["p_enu_m"][1].get<double>());
  CHECK_EQUAL(1.25, j["v_enu_mps"][1].get<double>());
  CHECK_EQUAL(4u, j["q_nb"].size());
  DOUBLES_EQUAL(90.0, j["yaw_deg"].get<double>(), 1e-9);  // body x east: 90° from north
  DOUBLES_EQUAL(0.75, j["fix_age_s"].get<double>(), 1e-12);
  CHECK_EQUAL(0.625, j["r95_m"].get<double>());
  m.row.r95_m = 1e300;  // implausible: not sent
  CHECK_TRUE(nlohmann::json::parse(formatSolutionJson(m))["r95_m"].is_null());
  m.row.r95_m = 0.625;
  CHECK_EQUAL(7u, j["fixes_applied"].get<std::uint64_t>());
  CHECK_EQUAL(3u, j["fixes_rejected"].get<std::uint64_t>());
  CHECK_TRUE(j["corrected"].get<bool>());
  // Body x north (a yaw of +90° from east about up): heading 0; body x west: 270.
  m.row.q_nb = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  DOUBLES_EQUAL(0.0, nlohmann::json::parse(formatSolutionJson(m))["yaw_deg"].get<double>(), 1e-9);
  m.row.q_nb = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  DOUBLES_EQUAL(270.0, nlohmann::json::parse(formatSolutionJson(m))["yaw_deg"].get<double>(), 1e-9);
}

TEST(SolutionStream, NothingIsInventedWhileInitialising) {
  SolutionMessage m;
  m.row.status = "initialising";
  const nlohmann::json j = nlohmann::json::parse(formatSolutionJson(m));
  CHECK_FALSE(j["valid"].get<bool>());
  CHECK_TRUE(j["p_enu_m"].is_null());
  CHECK_TRUE(j["v_enu_mps"].is_null());
  CHECK_TRUE(j["q_nb"].is_null());
  CHECK_TRUE(j["yaw_deg"].is_null());
  CHECK_TRUE(j["fix_age_s"].is_null());  // no fix yet
  CHECK_TRUE(j["r95_m"].is_null());
}

TEST(SolutionStream, TheHistogramsQuantilesLandInTheirBins) {
  DurationHistogram h;
  CHECK_EQUAL(0, h.quantileUs(0.5));
  for (int i = 0; i < 990; ++i) h.add(25);   // the 20-30 µs bin
  for (int i = 0; i < 9; ++i) h.add(1'005);  // 1,000-1,010 µs
  h.add(80'000);                             // beyond the last bin: counted there, the max exact
  CHECK_EQUAL(1000u, h.count());
  CHECK_EQUAL(30, h.quantileUs(0.5));
  CHECK_EQUAL(30, h.quantileUs(0.99));
  CHECK_EQUAL(1'010, h.quantileUs(0.999));
  CHECK_EQUAL(80'000, h.maxUs());
  DOUBLES_EQUAL((990.0 * 25 + 9 * 1005 + 80'000) / 1000.0, h.meanUs(), 1e-9);
  h.add(-5);  // a clock that went backwards counts as 0
  CHECK_EQUAL(1001u, h.count());
}

TEST(SolutionStream, TheBinaryRecordRoundTripsAndRefusesOthers) {
  SolutionMessage m;
  m.seq = 0x0102030405060708ull;
  m.t_mono_us = -5;
  m.row.t_us = 99'000'001;
  m.row.position_valid = true;
  m.row.p_n_m = {1e6 + 0.123456789, -2.5, 3.25};
  m.row.v_n_mps = {0.5, -0.25, 0.125};
  m.row.q_nb = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  m.row.fix_age_s = 1.5;
  m.row.r95_m = 2.375;
  m.row.status = "coasting";
  m.fixes_applied = 12;
  m.fixes_rejected = 4;
  m.corrected = true;
  std::array<std::uint8_t, irbnav::tools::kSolutionBinaryBytes> b{};
  irbnav::tools::encodeSolutionBinary(m, b);
  CHECK_EQUAL(0, std::memcmp(b.data(), "IRBS", 4));
  CHECK_EQUAL(2, b[4]);        // version 2: with the radius
  CHECK_EQUAL(2, b[5]);        // coasting
  CHECK_EQUAL(0x0F, b[6]);     // valid, corrected, fix age known, radius known
  CHECK_EQUAL(0x08, b[8]);     // seq, little-endian
  SolutionMessage d;
  CHECK_TRUE(irbnav::tools::decodeSolutionBinary(b, d));
  CHECK_EQUAL(m.seq, d.seq);
  CHECK_EQUAL(-5, d.t_mono_us);
  CHECK_EQUAL(99'000'001, d.row.t_us);
  CHECK(d.row.p_n_m == m.row.p_n_m);  // f64 on the wire: exact
  CHECK_EQUAL(0.125, d.row.v_n_mps.z());
  CHECK_EQUAL(-0.5, d.row.q_nb.y());
  DOUBLES_EQUAL(1.5, d.row.fix_age_s, 1e-7);
  CHECK_EQUAL(2.375, d.row.r95_m);  // exact in f32
  STRCMP_EQUAL("coasting", d.row.status.c_str());
  CHECK_TRUE(d.corrected);
  CHECK_EQUAL(12u, d.fixes_applied);
  std::array<std::uint8_t, irbnav::tools::kSolutionBinaryBytes> bad = b;
  bad[0] = 'X';
  CHECK_FALSE(irbnav::tools::decodeSolutionBinary(bad, d));
  bad = b;
  bad[6] |= 0x10;  // an unknown flag
  CHECK_FALSE(irbnav::tools::decodeSolutionBinary(bad, d));
  CHECK_FALSE(irbnav::tools::decodeSolutionBinary(std::span<const std::uint8_t>(b.data(), 95), d));
  bad = b;
  const float negative = -1.0f;
  std::memcpy(bad.data() + 96, &negative, 4);  // flagged known, but not a radius
  CHECK_FALSE(irbnav::tools::decodeSolutionBinary(bad, d));
  const float huge = 1e30f;
  std::memcpy(bad.data() + 96, &huge, 4);  // beyond any radius
  CHECK_FALSE(irbnav::tools::decodeSolutionBinary(bad, d));
  // A version-1 record (the first 96 bytes, version 1, no radius flag) is still read, without a radius.
  std::array<std::uint8_t, irbnav::tools::kSolutionBinaryV1Bytes> v1{};
  std::memcpy(v1.data(), b.data(), v1.size());
  v1[4] = 1;
  v1[6] = 0x07;
  CHECK_TRUE(irbnav::tools::decodeSolutionBinary(v1, d));
  CHECK(d.row.p_n_m == m.row.p_n_m);
  CHECK_EQUAL(-1.0, d.row.r95_m);
  v1[6] = 0x0F;  // version 1 had no radius
  CHECK_FALSE(irbnav::tools::decodeSolutionBinary(v1, d));
  std::array<std::uint8_t, irbnav::tools::kSolutionBinaryBytes> v2_as_v1 = b;
  v2_as_v1[4] = 1;  // 100 bytes claiming version 1
  CHECK_FALSE(irbnav::tools::decodeSolutionBinary(v2_as_v1, d));
}

TEST(SolutionStream, NmeaSentencesCarryTheRightChecksumPositionAndHeading) {
  // The checksum of NMEA-0183's classic GGA example.
  STRCMP_EQUAL("$GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,*47\r\n",
               irbnav::tools::nmeaSentence("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,").c_str());
  SolutionMessage m;
  m.row.position_valid = true;
  m.row.status = "tracking";
  m.row.q_nb = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));  // body x north
  const irbnav::core::GeodeticPoint origin{45.0625, 7.6625, 300.0};
  const std::string s = irbnav::tools::formatSolutionNmea(m, origin, 12 * 3600.0 + 34 * 60.0 + 56.5);
  CHECK_TRUE(s.rfind("$GPGGA,123456.50,4503.75000,N,00739.75000,E,6,00,,300.000,M,0.0,M,,*", 0) == 0);
  CHECK_TRUE(s.find("$GPHDT,0.00,T*") != std::string::npos);
  // 1 km north is 0.540' of latitude at 45° (1 km over the meridian radius, 6,367 km).
  m.row.p_n_m = {0.0, 1000.0, 0.0};
  const std::string north = irbnav::tools::formatSolutionNmea(m, origin, 0.0);
  CHECK_TRUE_TEXT(north.find(",4504.28") != std::string::npos, north.c_str());
  m.row.position_valid = false;
  CHECK_TRUE(irbnav::tools::formatSolutionNmea(m, origin, 0.0).rfind("$GPGGA,000000.00,,,,,0,00,", 0) == 0);
}
