// The TUM trajectory form (tools/nav/tum_trajectory.hpp, docs/formats.md): a round trip of replay's rows,
// errors that name the file, line, column and field, the format's names; and the eval plot's round ticks and
// its title naming the walk (tools/nav/svg_plot.hpp).
#include "irbnav/tools/tum_trajectory.hpp"

#include <cmath>
#include <string>

#include "irbnav/tools/svg_plot.hpp"

#include "tools_test_util.hpp"

#include "CppUTest/TestHarness.h"

using namespace irbnav;
using irbnav::test::scratchFile;

namespace {

std::string tumError(const std::string& name, const std::string& text) {
  std::vector<tools::ReferencePose> poses;
  std::string err;
  CHECK_FALSE(tools::readTumPoses(scratchFile(name, text), poses, err));
  return err;
}

tools::TrajectoryRow row(hal::TimeUs t_us, bool valid, double e_m) {
  tools::TrajectoryRow r;
  r.t_us = t_us;
  r.position_valid = valid;
  r.p_n_m = Eigen::Vector3d(e_m, -2.125, 0.5);
  r.q_nb = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1.0, 2.0, 3.0).normalized()));
  r.v_n_mps = Eigen::Vector3d(0.5, 0.25, 0.0);
  r.r95_m = valid ? 0.8 : -1.0;
  r.status = valid ? "tracking" : "initialising";
  return r;
}

}  // namespace

TEST_GROUP(TumTrajectory){};

TEST(TumTrajectory, ReplayRowsRoundTripAndRowsWithoutAPositionAreLeftOut) {
  const std::vector<tools::TrajectoryRow> in{row(-5'000'000, false, 0.0), row(1'000'001, true, 1.25),
                                             row(2'000'002, true, -3.000004)};
  std::string text = "# a comment\n";
  for (const tools::TrajectoryRow& r : in) {
    const std::string line = tools::formatTumRow(r);
    CHECK_EQUAL(r.position_valid, !line.empty());
    if (!line.empty()) text += line + "\n";
  }
  STRCMP_EQUAL("1.000001 1.250000 -2.125000 0.500000", tools::formatTumRow(in[1]).substr(0, 36).c_str());
  std::vector<tools::TrajectoryRow> out;
  std::string err;
  CHECK_TRUE_TEXT(tools::readTumTrajectory(scratchFile("round.tum", text), out, err), err.c_str());
  LONGS_EQUAL(2, out.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const tools::TrajectoryRow& a = in[i + 1];
    const tools::TrajectoryRow& b = out[i];
    LONGS_EQUAL(a.t_us, b.t_us);  // six decimals: µs exact
    CHECK_TRUE(b.position_valid);
    CHECK((a.p_n_m - b.p_n_m).cwiseAbs().maxCoeff() <= 5e-7);
    CHECK(a.q_nb.angularDistance(b.q_nb) < 1e-8);  // qx qy qz qw, the scalar last
    DOUBLES_EQUAL(-1.0, b.r95_m, 0.0);              // the form has no radius, velocity or fix age
    DOUBLES_EQUAL(-1.0, b.fix_age_s, 0.0);
    CHECK(b.v_n_mps.isZero());
  }
}

TEST(TumTrajectory, ErrorsNameFileLineColumnAndField) {
  std::string err = tumError("count.tum", "# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n");
  CHECK_TEXT(err.find("count.tum:3:") != std::string::npos && err.find("7 fields, expected 8") != std::string::npos,
             err.c_str());
  err = tumError("num.tum", "1 0 0 0 0 0 0 1\n2 0 x 0 0 0 0 1\n");
  CHECK_TEXT(err.find("num.tum:2: column 3 'y': expected a finite number") != std::string::npos, err.c_str());
  err = tumError("quat.tum", "1 0 0 0 0 0 0 2\n");
  CHECK_TEXT(err.find("quat.tum:1: column 5 'qx': expected a unit quaternion") != std::string::npos, err.c_str());
  err = tumError("time.tum", "1 0 0 0 0 0 0 1\n1 0 0 0 0 0 0 1\n");
  CHECK_TEXT(err.find("time.tum:2: column 1 't': time does not increase") != std::string::npos, err.c_str());
  err = tumError("far.tum", "1 0 0 1e300 0 0 0 1\n");
  CHECK_TEXT(err.find("far.tum:1: column 4 'z': position beyond") != std::string::npos, err.c_str());
  err = tumError("empty.tum", "# only a comment\n\n");
  CHECK_TEXT(err.find("no pose") != std::string::npos, err.c_str());
  std::vector<tools::ReferencePose> ref;
  CHECK_FALSE(tools::readReferenceAs(tools::TrajectoryFormat::kTum, scratchFile("one.tum", "1 0 0 0 0 0 0 1\n"), ref,
                                     err));
  CHECK_TEXT(err.find("need at least 2") != std::string::npos, err.c_str());
}

TEST(TumTrajectory, TheFormatIsNamedOrTakenFromTheExtension) {
  tools::TrajectoryFormat f = tools::TrajectoryFormat::kIrbnav;
  CHECK_TRUE(tools::trajectoryFormatFromName("auto", "walk/out.tum", f));
  CHECK(f == tools::TrajectoryFormat::kTum);
  CHECK_TRUE(tools::trajectoryFormatFromName("auto", "walk/out.csv", f));
  CHECK(f == tools::TrajectoryFormat::kIrbnav);
  CHECK_TRUE(tools::trajectoryFormatFromName("tum", "-", f));
  CHECK(f == tools::TrajectoryFormat::kTum);
  CHECK_FALSE(tools::trajectoryFormatFromName("kitti", "x.txt", f));
}

TEST(TumTrajectory, PlotTicksAreRoundAndTheTitleNamesTheWalk) {
  tools::AxisTicks t = tools::niceTicks(0.0, 4.37);
  DOUBLES_EQUAL(1.0, t.step, 0.0);
  LONGS_EQUAL(5, t.values.size());
  LONGS_EQUAL(0, t.decimals);
  t = tools::niceTicks(-3.2, 7.9);
  DOUBLES_EQUAL(2.0, t.step, 0.0);
  DOUBLES_EQUAL(-2.0, t.values.front(), 0.0);
  DOUBLES_EQUAL(6.0, t.values.back(), 0.0);
  t = tools::niceTicks(0.013, 0.051);
  DOUBLES_EQUAL(0.01, t.step, 1e-15);
  LONGS_EQUAL(2, t.decimals);
  LONGS_EQUAL(4, t.values.size());  // 0.02 ... 0.05
  t = tools::niceTicks(-118.0, 1234.0);
  DOUBLES_EQUAL(500.0, t.step, 0.0);  // 200 would give 7 ticks, over the 6 allowed
  for (double lo : {-7.3, 0.0, 1e-4, 250.0}) {
    for (double span : {1e-3, 0.37, 3.0, 41.0, 999.0}) {
      const tools::AxisTicks k = tools::niceTicks(lo, lo + span);
      CHECK(k.values.size() >= 2 && k.values.size() <= 6);
      const double mantissa = k.step / std::pow(10.0, std::floor(std::log10(k.step) + 1e-9));
      CHECK(std::fabs(mantissa - 1.0) < 1e-9 || std::fabs(mantissa - 2.0) < 1e-9 || std::fabs(mantissa - 5.0) < 1e-9);
      for (const double v : k.values) CHECK(v >= lo - 1e-9 && v <= lo + span + 1e-9);
    }
  }
  CHECK(tools::niceTicks(1.0, 1.0).values.empty());
  CHECK(tools::niceTicks(0.0, INFINITY).values.empty());
  STRCMP_EQUAL("Thibaud_iPhone5_NoDist_Texting: tr.csv against the reference",
               tools::plotTitle("/tmp/run-1234/tr.csv", "build/accuracy/walks/Thibaud_iPhone5_NoDist_Texting/truth.csv")
                   .c_str());
  STRCMP_EQUAL("corridor_walk: out.tum against the reference",
               tools::plotTitle("out.tum", "/data/corridor_walk.csv").c_str());
}
