// The paper's accuracy figures: mean, 67 % and 95 % of absolute errors, and which rows are measured.
#include "irbnav/tools/error_stats.hpp"

#include <algorithm>
#include <cmath>

#include "CppUTest/TestHarness.h"

using namespace irbnav;

TEST_GROUP(ErrorStats){};

TEST(ErrorStats, PercentilesInterpolateBetweenOrderStatisticsLikeNumpy) {
  // numpy.percentile([1..10], 67) = 7.03, (.., 95) = 9.55; the input order does not matter.
  std::vector<double> v{10, 3, 1, 7, 2, 9, 4, 8, 6, 5};
  const tools::ErrorStats s = tools::errorStats(v);
  DOUBLES_EQUAL(5.5, s.mean_m, 1e-12);
  DOUBLES_EQUAL(7.03, s.p67_m, 1e-12);
  DOUBLES_EQUAL(9.55, s.p95_m, 1e-12);
  DOUBLES_EQUAL(10.0, s.max_m, 0.0);
  std::vector<double> one{0.25};
  DOUBLES_EQUAL(0.25, tools::errorStats(one).p95_m, 0.0);
}

TEST(ErrorStats, EvaluateMeasuresAbsoluteEastNorthAnd2DAndCountsTheRowsLeftOut) {
  std::vector<tools::ReferencePose> ref(2);
  ref[0].t_us = 0;
  ref[1].t_us = 10'000'000;
  ref[1].p_n_m = {10, 0, 0};  // 1 m/s east
  std::vector<tools::TrajectoryRow> traj;
  tools::TrajectoryRow r;
  r.t_us = 0;  // initialising
  traj.push_back(r);
  r.position_valid = true;
  for (int k = 1; k <= 9; ++k) {
    r.t_us = k * 1'000'000;
    r.p_n_m = {k + (k % 2 == 0 ? 0.3 : -0.3), 0.4, 0};  // |E| 0.3, |N| 0.4, 2D 0.5
    traj.push_back(r);
  }
  r.t_us = 11'000'000;  // outside the reference
  traj.push_back(r);
  tools::EvalResult ev;
  std::string err;
  CHECK_TRUE(tools::evaluate(ref, traj, 2'000'000, ev, err));
  LONGS_EQUAL(8, ev.rows_used);
  LONGS_EQUAL(1, ev.rows_initialising);
  LONGS_EQUAL(1, ev.rows_before_after);
  LONGS_EQUAL(1, ev.rows_outside);
  DOUBLES_EQUAL(0.3, ev.east.mean_m, 1e-9);
  DOUBLES_EQUAL(0.4, ev.north.p95_m, 1e-9);
  DOUBLES_EQUAL(0.5, ev.horizontal.p67_m, 1e-9);
  DOUBLES_EQUAL(0.3, ev.series[0].e_m, 1e-9);  // k = 2: signed, estimate minus reference
  CHECK_FALSE(tools::evaluate(ref, traj, 20'000'000, ev, err));
  STRCMP_CONTAINS("no trajectory row to evaluate: 1 initialising, 0 lost, 10 before --after", err.c_str());
}

TEST(ErrorStats, TheShareWithinTheRadiusCountsOnlyTheMeasuredRowsThatHaveOne) {
  std::vector<tools::ReferencePose> ref(2);
  ref[1].t_us = 10'000'000;
  std::vector<tools::TrajectoryRow> traj;
  // Errors of 0.5 m east; radii 1, 0.5 (on the edge: inside), 0.25, none; and one row before --after.
  for (double radius : {1.0, 0.5, 0.25, -1.0, 5.0}) {
    tools::TrajectoryRow r;
    r.t_us = static_cast<irbnav::hal::TimeUs>(traj.size() + 1) * 1'000'000;
    r.position_valid = true;
    r.p_n_m = {0.5, 0.0, 0.0};
    r.r95_m = radius;
    r.status = "tracking";
    traj.push_back(r);
  }
  traj.back().t_us = 500'000;  // the 5 m radius, before --after
  std::rotate(traj.begin(), traj.end() - 1, traj.end());
  tools::EvalResult e;
  std::string err;
  CHECK_TRUE_TEXT(tools::evaluate(ref, traj, 900'000, e, err), err.c_str());
  LONGS_EQUAL(4, e.rows_used);
  LONGS_EQUAL(3, e.rows_with_radius);
  LONGS_EQUAL(2, e.rows_within_radius);
  DOUBLES_EQUAL(2.0 / 3.0, e.withinRadius(), 1e-12);
  tools::EvalResult none;
  traj.resize(1);
  traj[0].t_us = 2'000'000;
  traj[0].r95_m = -1.0;
  CHECK_TRUE(tools::evaluate(ref, traj, 0, none, err));
  CHECK(none.withinRadius() < 0.0);  // no radius at all: not 0 %
}

TEST(ErrorStats, TheErrorByFixAgeBinsTheUsedRowsByTheTimeSinceTheirFixAndPoolsTheOldestInTheLastBin) {
  std::vector<tools::ReferencePose> ref(2);
  ref[1].t_us = 100'000'000;
  std::vector<tools::TrajectoryRow> traj;
  tools::TrajectoryRow r;
  r.position_valid = true;
  // Row k is k·0.5 s after its fix, 0.1·k m east of the truth; row 0 has no fix yet (age −1).
  for (int k = 0; k <= 12; ++k) {
    r.t_us = k * 1'000'000;
    r.fix_age_s = k == 0 ? -1.0 : 0.5 * k;
    r.p_n_m = {0.1 * k, 0, 0};
    traj.push_back(r);
  }
  tools::EvalResult e;
  std::string err;
  CHECK_TRUE(tools::evaluate(ref, traj, 0, e, err));
  // Bins of 2 s, at most 3: [0, 2) holds ages 0.5, 1, 1.5; [2, 4) 2 .. 3.5; the last every age from 4 s on.
  const std::vector<tools::FixAgeBin> bins = tools::errorByFixAge(e, 2.0, 3);
  LONGS_EQUAL(3, bins.size());
  DOUBLES_EQUAL(0.0, bins[0].from_s, 0.0);
  DOUBLES_EQUAL(2.0, bins[0].to_s, 0.0);
  LONGS_EQUAL(3, bins[0].rows);
  DOUBLES_EQUAL(0.2, bins[0].horizontal.mean_m, 1e-12);
  LONGS_EQUAL(4, bins[1].rows);
  DOUBLES_EQUAL(0.7, bins[1].horizontal.max_m, 1e-12);
  DOUBLES_EQUAL(4.0, bins[2].from_s, 0.0);
  CHECK_TRUE(std::isinf(bins[2].to_s));
  LONGS_EQUAL(5, bins[2].rows);  // ages 4 .. 6
  DOUBLES_EQUAL(1.2, bins[2].horizontal.max_m, 1e-12);
  // An empty bin is left out: bins of 0.25 s see only ages on the half second.
  const std::vector<tools::FixAgeBin> fine = tools::errorByFixAge(e, 0.25, 100);
  LONGS_EQUAL(12, fine.size());
  DOUBLES_EQUAL(0.5, fine[0].from_s, 0.0);
  // Without fix ages (a TUM trajectory) there is no bin.
  for (tools::TrajectoryRow& t : traj) t.fix_age_s = -1.0;
  CHECK_TRUE(tools::evaluate(ref, traj, 0, e, err));
  LONGS_EQUAL(0, tools::errorByFixAge(e, 1.0, 20).size());
}
