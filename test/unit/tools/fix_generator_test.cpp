// IRB-like fixes from a reference: times, latency and jitter, noise of the stated sigma, a misstated sigma,
// determinism.
#include "irbnav/tools/fix_generator.hpp"

#include <cmath>

#include "CppUTest/TestHarness.h"

using namespace irbnav;

namespace {
std::vector<tools::ReferencePose> line(double seconds) {
  std::vector<tools::ReferencePose> ref;
  for (int k = 0; k <= static_cast<int>(seconds * 100); ++k) {
    tools::ReferencePose p;
    p.t_us = k * 10'000;
    p.p_n_m = {0.012 * k, -0.006 * k, 1.0};
    p.q_nb = Eigen::Quaterniond(Eigen::AngleAxisd(0.001 * k, Eigen::Vector3d::UnitZ()));
    ref.push_back(p);
  }
  return ref;
}
}  // namespace

TEST_GROUP(FixGenerator){};

TEST(FixGenerator, ExactFixesSampleTheReferenceAtTheIntervalWithTheLatency) {
  tools::FixPlan plan;
  plan.interval_s = 2.0;
  plan.latency_s = 1.5;
  plan.first_s = 0.5;
  const auto fixes = tools::generateFixes(line(20.0), plan);
  LONGS_EQUAL(10, fixes.size());  // 0.5, 2.5, ..., 18.5
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    const hal::TimeUs tc = 500'000 + static_cast<hal::TimeUs>(i) * 2'000'000;
    LONGS_EQUAL(tc, fixes[i].t_meas_us);
    LONGS_EQUAL(tc + 1'500'000, fixes[i].t_rx_us);
    DOUBLES_EQUAL(0.012 * tc / 10'000.0, fixes[i].p_n_m[0], 1e-9);
    CHECK_TRUE(fixes[i].has_attitude);
    DOUBLES_EQUAL(std::cos(0.0005 * tc / 10'000.0), fixes[i].q_nb[0], 1e-9);
    LONGS_EQUAL(i, fixes[i].sequence);
  }
}

TEST(FixGenerator, NoiseHasTheStatedSigmaJitterStaysInItsBoundAndTheSeedRepeats) {
  tools::FixPlan plan;
  plan.interval_s = 0.05;
  plan.latency_s = 0.2;
  plan.jitter_s = 0.3;  // arrival in [capture, capture + 0.5]: never before the capture
  plan.sigma_pos_m = 0.3;
  plan.sigma_att_rad = 0.01745;
  plan.seed = 42;
  const auto ref = line(200.0);
  const auto fixes = tools::generateFixes(ref, plan);
  LONGS_EQUAL(4001, fixes.size());
  double sp = 0.0, sa = 0.0;
  hal::DurationUs lat_min = INT64_MAX, lat_max = 0;
  std::size_t hint = 0;
  for (const hal::AbsoluteFix& f : fixes) {
    tools::ReferencePose r;
    CHECK_TRUE(tools::interpolateReference(ref, f.t_meas_us, r, &hint));
    for (int i = 0; i < 3; ++i) sp += std::pow(f.p_n_m[static_cast<std::size_t>(i)] - r.p_n_m(i), 2);
    const Eigen::Quaterniond q(f.q_nb[0], f.q_nb[1], f.q_nb[2], f.q_nb[3]);
    sa += std::pow(Eigen::AngleAxisd(r.q_nb.conjugate() * q).angle(), 2);
    lat_min = std::min(lat_min, f.t_rx_us - f.t_meas_us);
    lat_max = std::max(lat_max, f.t_rx_us - f.t_meas_us);
    DOUBLES_EQUAL(0.3, f.sigma_pos_m, 0.0);
  }
  const double n = static_cast<double>(fixes.size());
  DOUBLES_EQUAL(0.3, std::sqrt(sp / (3 * n)), 0.3 * 0.05);       // per-axis σ within 5 %
  DOUBLES_EQUAL(0.01745, std::sqrt(sa / (3 * n)), 0.01745 * 0.05);  // rotation angle² = 3σ² on average
  CHECK(lat_min >= 0 && lat_min < 20'000);  // clamped at the capture; reached often
  CHECK(lat_max <= 500'000 && lat_max > 480'000);
  const auto again = tools::generateFixes(ref, plan);
  DOUBLES_EQUAL(fixes[1234].p_n_m[1], again[1234].p_n_m[1], 0.0);
  plan.seed = 43;
  CHECK(tools::generateFixes(ref, plan)[1234].p_n_m[1] != fixes[1234].p_n_m[1]);
}

TEST(FixGenerator, AMisstatedSigmaScalesWhatTheFixesStateNotTheirNoise) {
  tools::FixPlan plan;
  plan.interval_s = 0.5;
  plan.sigma_pos_m = 0.3;
  plan.sigma_att_rad = 0.01745;
  const auto ref = line(60.0);
  const auto honest = tools::generateFixes(ref, plan);
  plan.stated_scale = 2.0;  // a service that claims twice its noise
  const auto claimed = tools::generateFixes(ref, plan);
  LONGS_EQUAL(honest.size(), claimed.size());
  for (std::size_t i = 0; i < honest.size(); ++i) {
    DOUBLES_EQUAL(0.6, claimed[i].sigma_pos_m, 1e-15);
    DOUBLES_EQUAL(2.0 * 0.01745, claimed[i].sigma_att_rad, 1e-15);
    for (std::size_t k = 0; k < 3; ++k) DOUBLES_EQUAL(honest[i].p_n_m[k], claimed[i].p_n_m[k], 0.0);
    for (std::size_t k = 0; k < 4; ++k) DOUBLES_EQUAL(honest[i].q_nb[k], claimed[i].q_nb[k], 0.0);
  }
}

TEST(FixGenerator, PositionOnlyFixesCarryNoAttitude) {
  tools::FixPlan plan;
  plan.attitude = false;
  const auto fixes = tools::generateFixes(line(5.0), plan);
  LONGS_EQUAL(6, fixes.size());
  CHECK_FALSE(fixes[3].has_attitude);
  DOUBLES_EQUAL(0.0, fixes[3].sigma_att_rad, 0.0);
}
