// irbnav's own files (docs/formats.md): exact round trips, and errors that name file, line, column and
// what was expected.
#include "irbnav/tools/nav_files.hpp"

#include <string>

#include "tools_test_util.hpp"

#include "CppUTest/TestHarness.h"

using namespace irbnav;
using irbnav::test::scratchFile;

namespace {
const char* kFixHeader = "t_capture_s,t_arrival_s,e_m,n_m,u_m,qw,qx,qy,qz,sigma_pos_m,sigma_att_rad\n";
const char* kRefHeader = "t_s,e_m,n_m,u_m,qw,qx,qy,qz\n";

std::string fixesError(const std::string& name, const std::string& text) {
  std::vector<hal::AbsoluteFix> f;
  std::string err;
  CHECK_FALSE(tools::readFixes(scratchFile(name, text), f, err));
  return err;
}
}  // namespace

TEST_GROUP(NavFiles){};

TEST(NavFiles, FixesRoundTripExactlyWithAndWithoutAttitude) {
  std::vector<hal::AbsoluteFix> in(2);
  in[0].t_meas_us = 1'000'001;
  in[0].t_rx_us = 3'000'001;
  in[0].p_n_m = {1.25, -2.5, 0.125};
  in[0].has_attitude = true;
  in[0].q_nb = {0.5, 0.5, -0.5, 0.5};
  in[0].sigma_pos_m = 0.3;
  in[0].sigma_att_rad = 0.0174533;
  in[1].t_meas_us = -2'000'000;  // negative times are written and read exactly too
  in[1].t_rx_us = -1'500'000;
  in[1].p_n_m = {3, 4, 5};
  std::string err;
  const std::string path = irbnav::test::scratchDir() + "/round.csv";
  CHECK_TRUE(tools::writeFixes(path, in, "a comment\nover two lines", err));
  std::vector<hal::AbsoluteFix> out;
  CHECK_TRUE_TEXT(tools::readFixes(path, out, err), err.c_str());
  LONGS_EQUAL(2, out.size());
  LONGS_EQUAL(in[0].t_meas_us, out[0].t_meas_us);
  LONGS_EQUAL(in[0].t_rx_us, out[0].t_rx_us);
  CHECK_TRUE(out[0].has_attitude);
  DOUBLES_EQUAL(0.5, out[0].q_nb[0], 1e-12);
  DOUBLES_EQUAL(-0.5, out[0].q_nb[2], 1e-12);
  DOUBLES_EQUAL(0.3, out[0].sigma_pos_m, 1e-12);
  DOUBLES_EQUAL(1.25, out[0].p_n_m[0], 0.0);
  LONGS_EQUAL(-2'000'000, out[1].t_meas_us);
  CHECK_FALSE(out[1].has_attitude);
  DOUBLES_EQUAL(0.0, out[1].sigma_att_rad, 0.0);
  LONGS_EQUAL(1, out[1].sequence);
}

TEST(NavFiles, FixErrorsNameFileLineColumnAndWhatWasExpected) {
  std::string err = fixesError("badnum.csv", std::string("# c\n") + kFixHeader + "1.0,3.0,1,2,3,,,,,,\n1.5,3.5,1,x2,3,,,,,,\n");
  STRCMP_CONTAINS("badnum.csv:4: column 4 'n_m': expected a finite number, found 'x2'", err.c_str());
  err = fixesError("short.csv", std::string(kFixHeader) + "1.0,3.0,1,2\n");
  STRCMP_CONTAINS("short.csv:2: 4 fields, expected 11", err.c_str());
  err = fixesError("partialq.csv", std::string(kFixHeader) + "1.0,3.0,1,2,3,1,0,,,0.1,\n");
  STRCMP_CONTAINS("partialq.csv:2: column 6 'qw': expected all four quaternion fields or none", err.c_str());
  err = fixesError("norm.csv", std::string(kFixHeader) + "1.0,3.0,1,2,3,1,1,0,0,,\n");
  STRCMP_CONTAINS("norm.csv:2: column 6 'qw': expected a unit quaternion (w,x,y,z) within 0.01 of norm 1, found "
                  "norm 1.41421", err.c_str());
  err = fixesError("sigma.csv", std::string(kFixHeader) + "1.0,3.0,1,2,3,,,,,-1,\n");
  STRCMP_CONTAINS("sigma.csv:2: column 10 'sigma_pos_m': expected a position sigma of 0 (not given) or 0.001-1000 m, "
                  "found -1", err.c_str());
  err = fixesError("bigsigma.csv", std::string(kFixHeader) + "1.0,3.0,1,2,3,1,0,0,0,0.3,1e160\n");
  STRCMP_CONTAINS("bigsigma.csv:2: column 11 'sigma_att_rad': expected an attitude sigma of 0 (not given) or "
                  "0.000174533-1.5708 rad (0.01-90 deg), found 1e+160", err.c_str());
  err = fixesError("far.csv", std::string(kFixHeader) + "1.0,3.0,1,1e300,3,,,,,,\n");
  STRCMP_CONTAINS("far.csv:2: column 4 'n_m': expected a position within ±100000 m of the origin (the working "
                  "area), found 1e+300", err.c_str());
  err = fixesError("overflow.csv", std::string(kFixHeader) + "1.0,9000000000000,1,2,3,,,,,,\n");
  STRCMP_CONTAINS("overflow.csv:2: column 2 't_arrival_s': expected a time within ±4503599627 s", err.c_str());
  err = fixesError("time.csv", std::string(kFixHeader) + "1.0s,3.0,1,2,3,,,,,,\n");
  STRCMP_CONTAINS("time.csv:2: column 1 't_capture_s': expected a time in seconds, found '1.0s'", err.c_str());
  err = fixesError("header.csv", "t_capture_s,t_arrival,e_m\n");
  STRCMP_CONTAINS("header.csv:1: column 2: expected 't_arrival_s', found 't_arrival'", err.c_str());
  err = fixesError("empty.csv", "# only a comment\n");
  STRCMP_CONTAINS("empty.csv: empty file: expected the header", err.c_str());
}

TEST(NavFiles, ReferenceMustIncreaseAndInterpolatesLinearlyAndBySlerp) {
  std::vector<tools::ReferencePose> ref;
  std::string err;
  CHECK_FALSE(tools::readReference(scratchFile("back.csv", std::string(kRefHeader) + "0,0,0,0,1,0,0,0\n0,1,0,0,1,0,0,0\n"),
                                   ref, err));
  STRCMP_CONTAINS("back.csv:3: column 1 't_s': time does not increase", err.c_str());
  const double s = std::sqrt(0.5);
  const std::string path =
      scratchFile("ref.csv", std::string(kRefHeader) + "0,0,0,0,1,0,0,0\n2,2,-4,1," + std::to_string(s) + ",0,0," +
                                 std::to_string(s) + "\n4,4,-8,2,0,0,0,1\n");
  CHECK_TRUE_TEXT(tools::readReference(path, ref, err), err.c_str());
  tools::ReferencePose p;
  std::size_t hint = 0;
  CHECK_TRUE(tools::interpolateReference(ref, 1'000'000, p, &hint));
  DOUBLES_EQUAL(1.0, p.p_n_m.x(), 1e-12);
  DOUBLES_EQUAL(-2.0, p.p_n_m.y(), 1e-12);
  // Halfway between identity and 90° about z: 45° about z.
  DOUBLES_EQUAL(std::cos(M_PI / 8), p.q_nb.w(), 1e-6);
  DOUBLES_EQUAL(std::sin(M_PI / 8), p.q_nb.z(), 1e-6);
  CHECK_TRUE(tools::interpolateReference(ref, 3'000'000, p, &hint));
  DOUBLES_EQUAL(3.0, p.p_n_m.x(), 1e-12);
  CHECK_TRUE(tools::interpolateReference(ref, 4'000'000, p, &hint));  // the last row itself
  DOUBLES_EQUAL(4.0, p.p_n_m.x(), 1e-12);
  CHECK_FALSE(tools::interpolateReference(ref, 4'000'001, p, &hint));
  CHECK_FALSE(tools::interpolateReference(ref, -1, p, &hint));
  CHECK_TRUE(tools::interpolateReference(ref, 500'000, p, &hint));  // backwards from the hint
  DOUBLES_EQUAL(0.5, p.p_n_m.x(), 1e-12);
}

TEST(NavFiles, ReferenceSearchFarFromTheHintFindsTheRightSegment) {
  std::vector<tools::ReferencePose> ref(1000);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    ref[i].t_us = static_cast<hal::TimeUs>(i) * 10'000;
    ref[i].p_n_m.x() = static_cast<double>(i);
  }
  tools::ReferencePose p;
  std::size_t hint = 3;
  for (hal::TimeUs t : {5'005'000, 9'985'000, 15'000, 9'990'000}) {
    CHECK_TRUE(tools::interpolateReference(ref, t, p, &hint));
    DOUBLES_EQUAL(static_cast<double>(t) / 10'000.0, p.p_n_m.x(), 1e-9);
  }
}

TEST(NavFiles, TrajectoryRowsRoundTripIncludingInitialisingRows) {
  tools::TrajectoryRow a;
  a.t_us = 10'000;
  a.status = "initialising";
  tools::TrajectoryRow b;
  b.t_us = 20'000;
  b.position_valid = true;
  b.p_n_m = {1.5, 2.5, -0.5};
  b.v_n_mps = {0.25, 0, 1};
  b.fix_age_s = 0.75;
  b.r95_m = 0.8125;
  b.status = "tracking";
  const std::string path = scratchFile("traj.csv", std::string("# x\n") + tools::kTrajectoryHeader + "\n" +
                                                      tools::formatTrajectoryRow(a) + "\n" +
                                                      tools::formatTrajectoryRow(b) + "\n");
  std::vector<tools::TrajectoryRow> rows;
  std::string err;
  CHECK_TRUE_TEXT(tools::readTrajectory(path, rows, err), err.c_str());
  LONGS_EQUAL(2, rows.size());
  CHECK_FALSE(rows[0].position_valid);
  DOUBLES_EQUAL(-1.0, rows[0].fix_age_s, 0.0);
  STRCMP_EQUAL("initialising", rows[0].status.c_str());
  CHECK_TRUE(rows[1].position_valid);
  DOUBLES_EQUAL(2.5, rows[1].p_n_m.y(), 1e-9);
  DOUBLES_EQUAL(1.0, rows[1].v_n_mps.z(), 1e-9);
  DOUBLES_EQUAL(0.75, rows[1].fix_age_s, 1e-9);
  DOUBLES_EQUAL(0.8125, rows[1].r95_m, 0.0);
  DOUBLES_EQUAL(-1.0, rows[0].r95_m, 0.0);
  STRCMP_EQUAL("tracking", rows[1].status.c_str());
}

TEST(NavFiles, ATrajectoryOfTheFormatBeforeTheRadiusIsStillRead) {
  const std::string path = scratchFile("traj-v1.csv",
                                       "t_s,e_m,n_m,u_m,qw,qx,qy,qz,ve_mps,vn_mps,vu_mps,fix_age_s,status\n"
                                       "0.000000,,,,,,,,,,,,initialising\n"
                                       "0.010000,0.1,0.2,1.3,1,0,0,0,1.0,0.0,0.0,0.010000,tracking\n");
  std::vector<tools::TrajectoryRow> rows;
  std::string err;
  CHECK_TRUE_TEXT(tools::readTrajectory(path, rows, err), err.c_str());
  LONGS_EQUAL(2, rows.size());
  DOUBLES_EQUAL(0.2, rows[1].p_n_m.y(), 1e-12);
  DOUBLES_EQUAL(0.01, rows[1].fix_age_s, 1e-12);
  DOUBLES_EQUAL(-1.0, rows[1].r95_m, 0.0);  // no radius in that format
  STRCMP_EQUAL("tracking", rows[1].status.c_str());
}

TEST(NavFiles, ARadiusThatIsNegativeOrWithoutAPositionIsRefusedWithItsColumn) {
  const std::string head = std::string(tools::kTrajectoryHeader) + "\n";
  std::vector<tools::TrajectoryRow> rows;
  std::string err;
  CHECK_FALSE(tools::readTrajectory(
      scratchFile("traj-neg.csv", head + "0.010000,0.1,0.2,1.3,1,0,0,0,1.0,0.0,0.0,0.010000,-0.5,tracking\n"), rows,
      err));
  STRCMP_CONTAINS(":2: column 13 'r95_m': a radius from 0 to 1e6 m", err.c_str());
  CHECK_FALSE(tools::readTrajectory(
      scratchFile("traj-huge.csv", head + "0.010000,0.1,0.2,1.3,1,0,0,0,1.0,0.0,0.0,0.010000,1e300,tracking\n"), rows,
      err));
  STRCMP_CONTAINS("column 13 'r95_m': a radius from 0 to 1e6 m", err.c_str());
  CHECK_FALSE(
      tools::readTrajectory(scratchFile("traj-nopos.csv", head + "0.000000,,,,,,,,,,,,0.5,initialising\n"), rows, err));
  STRCMP_CONTAINS("column 13 'r95_m': no radius without a position", err.c_str());
  CHECK_FALSE(tools::readTrajectory(
      scratchFile("traj-inf.csv", head + "0.010000,0.1,0.2,1.3,1,0,0,0,1.0,0.0,0.0,0.010000,1e999,tracking\n"), rows,
      err));
  STRCMP_CONTAINS("'r95_m'", err.c_str());
}

TEST(NavFiles, AWriteThatFailsIsReportedNotSilent) {
  tools::TextWriter w;
  std::string err;
  CHECK_TRUE(w.open("/dev/full", err));
  for (int i = 0; i < 10'000; ++i) w.line("0.000000,1,2,3,4,5,6");
  CHECK_FALSE(w.close(err));
  STRCMP_CONTAINS("/dev/full: writing failed", err.c_str());
  CHECK_FALSE(w.open("/no/such/dir/x.csv", err));
  STRCMP_CONTAINS("/no/such/dir/x.csv: cannot create the file", err.c_str());
}

TEST(NavFiles, ATrajectoryRowIsAlwaysTextAndNeverANonFiniteNumber) {
  tools::TrajectoryRow r;
  r.t_us = 1'500'000;
  r.position_valid = true;
  r.p_n_m = {1e300, -2.5, 0.0};  // finite: every digit written, nothing else (it once appended stack bytes)
  r.fix_age_s = 0.25;
  r.r95_m = std::numeric_limits<double>::infinity();  // never written: an empty cell
  r.status = "tracking";
  const std::string big = tools::formatTrajectoryRow(r);
  STRCMP_CONTAINS(",0.250000,,tracking", big.c_str());
  r.r95_m = 1e300;  // implausible: not written either
  STRCMP_CONTAINS(",0.250000,,tracking", tools::formatTrajectoryRow(r).c_str());
  r.r95_m = 0.5;
  STRCMP_CONTAINS(",0.250000,0.5000,tracking", tools::formatTrajectoryRow(r).c_str());
  CHECK(big.size() > 300);
  for (char c : big) CHECK(c == ',' || c == '.' || c == '-' || (c >= '0' && c <= '9') || (c >= 'a' && c <= 'z'));
  STRCMP_CONTAINS(",-2.500000,", big.c_str());
  r.p_n_m.x() = std::numeric_limits<double>::quiet_NaN();
  STRCMP_EQUAL("1.500000,,,,,,,,,,,,,lost", tools::formatTrajectoryRow(r).c_str());
  r.p_n_m.x() = 0.0;
  r.fix_age_s = std::numeric_limits<double>::infinity();
  STRCMP_EQUAL("1.500000,,,,,,,,,,,,,lost", tools::formatTrajectoryRow(r).c_str());
  r.position_valid = false;
  r.fix_age_s = -1.0;
  r.status = "initialising";
  STRCMP_EQUAL("1.500000,,,,,,,,,,,,,initialising", tools::formatTrajectoryRow(r).c_str());
}
