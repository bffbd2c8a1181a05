// The fixes' noise learnt online (core/fix_noise.hpp): the running mean of the post-fit estimates, clamped,
// its σ floor, the horizontal distance that decides which fixes teach; and on a simulated walk whose fixes
// state twice their noise, the filter learns about a quarter of the stated variance, while honest fixes
// leave it near 1.
#include "irbnav/core/fix_noise.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "irbnav/core/error_state_filter.hpp"
#include "irbnav/core/horizontal_radius.hpp"

#include "nav_scenario.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::ErrorStateFilter;
using irbnav::core::FilterConfig;
using irbnav::core::FixNoiseCalibration;
using irbnav::test::Scenario;
using irbnav::test::ScenarioSpec;

TEST_GROUP(FixNoise){};

TEST(FixNoise, TheScaleIsTheRunningMeanOfClampedPostFitEstimates) {
  FixNoiseCalibration<double> cal;
  const Eigen::Vector2d e(0.0, 0.0);
  const Eigen::Matrix2d half = Eigen::Matrix2d::Identity() * 0.045;  // P⁺ = σ²/2 with σ = 0.3: ρ = 0.5
  irbnav::core::learnFixNoise(cal, e, half, 0.3, 5);
  DOUBLES_EQUAL(0.75, cal.scale2, 1e-12);  // weight 1/2 against the prior 1
  for (int k = 0; k < 200; ++k) irbnav::core::learnFixNoise(cal, e, half, 0.3, 5);
  DOUBLES_EQUAL(0.5, cal.scale2, 1e-9);
  // A 5 m residual (a wrong scene match) counts as ρ = 5 at most.
  irbnav::core::learnFixNoise(cal, Eigen::Vector2d(5.0, 0.0), half, 0.3, 5);
  DOUBLES_EQUAL(0.5 + (5.0 - 0.5) / 5.0, cal.scale2, 1e-9);
  // Nothing non-finite is learnt, nor anything when off.
  const FixNoiseCalibration<double> before = cal;
  irbnav::core::learnFixNoise(cal, Eigen::Vector2d(NAN, 0.0), half, 0.3, 5);
  irbnav::core::learnFixNoise(cal, e, half, 0.3, 0);
  DOUBLES_EQUAL(before.scale2, cal.scale2, 0.0);
  LONGS_EQUAL(before.fixes, cal.fixes);
  // The σ used: the stated one (floored) times √ŝ, never below the floor.
  cal.scale2 = 0.25;
  DOUBLES_EQUAL(0.15, irbnav::core::fixSigmaUsed(cal, 0.3, 0.01), 1e-12);
  DOUBLES_EQUAL(0.01, irbnav::core::fixSigmaUsed(cal, 0.0, 0.01), 1e-12);
  // The teaching distance: r = (1, 0) m against P + σ² = 0.5 m² is 2; nothing formed from a NaN.
  DOUBLES_EQUAL(2.0, irbnav::core::horizontalDistance2<double>(Eigen::Vector2d(1.0, 0.0),
                                                              Eigen::Matrix2d::Identity() * 0.41, 0.3),
                1e-12);
  CHECK(std::isinf(irbnav::core::horizontalDistance2<double>(Eigen::Vector2d(NAN, 0.0), half, 0.3)));
}

namespace {
bool verbose() { return std::getenv("IRBNAV_TEST_VERBOSE") != nullptr; }

/// The learnt ŝ after a 60 s walk with fixes every second, 0.3 m of noise, stating stated_m.
template <typename S>
double learntScale2(double stated_m) {
  ScenarioSpec spec;
  spec.duration_s = 60.0;
  spec.fix_sigma_pos_m = 0.3;
  spec.fix_sigma_att_rad = 0.017;
  Scenario sc(spec);
  FilterConfig cfg;
  cfg.fix_noise_learning_fixes = 10;
  ErrorStateFilter<S> f(cfg);
  std::size_t next_fix = 0;
  for (const irbnav::hal::ImuSample& s : sc.samples()) {
    f.predict(s);
    while (next_fix < sc.fixes().size() && sc.fixes()[next_fix].t_meas_us == s.t_meas_us) {
      const irbnav::hal::AbsoluteFix& fx = sc.fixes()[next_fix++];
      if (!f.initialised()) {
        f.initialise(fx);
        continue;
      }
      f.updatePosition(irbnav::core::toVec3<S>(fx.p_n_m), stated_m);
      f.updateAttitude(irbnav::core::Quat<S>(static_cast<S>(fx.q_nb[0]), static_cast<S>(fx.q_nb[1]),
                                             static_cast<S>(fx.q_nb[2]), static_cast<S>(fx.q_nb[3])),
                       fx.sigma_att_rad);
    }
  }
  return static_cast<double>(f.fixNoiseScale2());
}
}  // namespace

TEST(FixNoise, AFilterLearnsThatItsFixesOverstateTheirNoise) {
  const double over = learntScale2<double>(0.6);    // true variance / stated = 0.25
  const double honest = learntScale2<double>(0.3);  // 1
  if (verbose()) std::printf("\n  learnt variance scale: stated 2x %.3f, honest %.3f", over, honest);
  CHECK(over > 0.12 && over < 0.45);
  CHECK(honest > 0.6 && honest < 1.4);
  CHECK(std::fabs(learntScale2<float>(0.6) - over) < 0.05);
}
