// Integrity monitoring (integrity.hpp): an estimate driven past what a rig can do is reported `lost`, counted
// by reason, never shown as tracking with a non-finite or absurd value, and restarted from the next fixes;
// fixes captured before the loss are refused. A healthy walk never trips the limits.
#include "irbnav/core/integrity.hpp"

#include <memory>

#include "nav_scenario.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::IntegrityFault;
using irbnav::core::NavStatus;
using irbnav::hal::DurationUs;
using irbnav::hal::kUsPerS;
using irbnav::test::FilterRig;
using irbnav::test::NavRig;
using irbnav::test::Scenario;
using irbnav::test::ScenarioSpec;

namespace {

ScenarioSpec walk() {
  ScenarioSpec spec;
  spec.duration_s = 30.0;
  spec.fix_sigma_pos_m = 0.3;
  spec.fix_sigma_att_rad = 0.017;
  return spec;
}

/// 150 m/s² on x from 10 s to 10.8 s: within every sensor's range (no door refuses it), beyond any walk (100 m/s
/// after 0.67 s). It is over by the next fix after the loss, from which the estimators restart.
std::vector<irbnav::hal::ImuSample> withPush(const std::vector<irbnav::hal::ImuSample>& in) {
  std::vector<irbnav::hal::ImuSample> out = in;
  for (auto& s : out) {
    if (s.t_meas_us >= 10 * kUsPerS && s.t_meas_us < 10'800'000) s.f_b_mps2[0] += 150.0;
  }
  return out;
}

/// What every output row must satisfy: tracking or coasting rows are finite and within the limits, lost and
/// initialising rows publish no position. Returns the number of lost rows.
template <typename S>
int checkOutputs(const std::vector<irbnav::core::NavOutput<S>>& outputs) {
  int lost = 0;
  for (const auto& o : outputs) {
    if (o.status == NavStatus::kLost) {
      ++lost;
      CHECK_FALSE(o.position_valid);
    }
    if (!o.position_valid) continue;
    CHECK(o.state.p_n_m.allFinite() && o.state.v_n_mps.allFinite());
    CHECK(o.state.v_n_mps.norm() <= S(100));
  }
  return lost;
}

template <typename S>
double finalError(const irbnav::core::NavOutput<S>& o, const Scenario& sc) {
  const double e = (o.state.p_n_m.template cast<double>() - sc.truthAt(o.state.t_us).p_n_m).template head<2>().norm();
  if (std::getenv("IRBNAV_TEST_VERBOSE") != nullptr) std::printf("\n  final 2D error after the loss: %.3f m", e);
  return e;
}

}  // namespace

TEST_GROUP(Integrity){};

TEST(Integrity, AHealthyWalkNeverTripsTheLimits) {
  Scenario sc(walk());
  sc.setLatency([](std::size_t) { return DurationUs{2} * kUsPerS; });
  auto nav = std::make_unique<NavRig<double>>();
  nav->run(sc.samples(), sc.byArrival());
  auto filter = std::make_unique<FilterRig<float>>();
  filter->run(sc.samples(), sc.byArrival());
  CHECK_EQUAL(0u, nav->nav.diagnostics().integrity.losses);
  CHECK_EQUAL(0u, filter->nav.diagnostics().integrity.losses);
  CHECK(nav->nav.output().status == NavStatus::kTracking);
  CHECK(filter->nav.output().status == NavStatus::kTracking);
}

TEST(Integrity, ThePapersNavigatorIsLostThenRestartsFromTheNextFixes) {
  Scenario sc(walk());
  sc.setLatency([](std::size_t) { return DurationUs{2} * kUsPerS; });  // fixes from before a loss arrive after it
  auto healthy = std::make_unique<NavRig<double>>();
  healthy->run(sc.samples(), sc.byArrival());
  auto rig = std::make_unique<NavRig<double>>();
  rig->run(withPush(sc.samples()), sc.byArrival());
  const auto& d = rig->nav.diagnostics();
  CHECK_EQUAL(1u, d.integrity.losses);
  CHECK_EQUAL(1u, d.integrity.of(IntegrityFault::kSpeedBeyondLimit));
  CHECK(d.integrity.fixes_before_reset >= 1);
  CHECK(checkOutputs(rig->outputs) > 0);
  CHECK(rig->nav.output().status == NavStatus::kTracking);
  // Once its windows hold only fixes after the push, it is the navigator that never saw it (to the drift
  // solver's convergence: its iterations start from the previous fix's drift, which differs).
  CHECK((rig->nav.output().state.p_n_m - healthy->nav.output().state.p_n_m).norm() < 1e-3);
  CHECK((rig->nav.output().state.v_n_mps - healthy->nav.output().state.v_n_mps).norm() < 1e-3);
}

TEST(Integrity, TheFilterIsLostThenRestartsFromTheNextFixesInFloatAndDouble) {
  Scenario sc(walk());
  sc.setLatency([](std::size_t) { return DurationUs{2} * kUsPerS; });
  auto healthy = std::make_unique<FilterRig<double>>();
  healthy->run(sc.samples(), sc.byArrival());
  const double healthy_error = finalError(healthy->nav.output(), sc);
  auto rd = std::make_unique<FilterRig<double>>();
  rd->run(withPush(sc.samples()), sc.byArrival());
  auto rf = std::make_unique<FilterRig<float>>();
  rf->run(withPush(sc.samples()), sc.byArrival());
  for (const auto* d : {&rd->nav.diagnostics(), &rf->nav.diagnostics()}) {
    CHECK(d->integrity.losses >= 1);
    CHECK(d->integrity.fixes_before_reset >= 1);
  }
  CHECK(checkOutputs(rd->outputs) > 0);
  CHECK(checkOutputs(rf->outputs) > 0);
  CHECK(rd->nav.output().status == NavStatus::kTracking);
  CHECK(rf->nav.output().status == NavStatus::kTracking);
  CHECK(finalError(rd->nav.output(), sc) < healthy_error + 0.5);
  CHECK(finalError(rf->nav.output(), sc) < healthy_error + 0.5);
}

TEST(Integrity, AFixFarBeyondAnyInnovationLosesTheFilterWhichRecovers) {
  // A plausible fix (inside the working area) 20 km from a walker: the estimate or the fix is lost.
  Scenario sc(walk());
  sc.fixes()[12].p_n_m[0] += 20'000.0;
  auto rig = std::make_unique<FilterRig<double>>();
  rig->run(sc.samples(), sc.byArrival());
  const auto& d = rig->nav.diagnostics();
  CHECK_EQUAL(1u, d.integrity.losses);
  CHECK_EQUAL(1u, d.integrity.of(IntegrityFault::kInnovationBeyondLimit));
  CHECK(checkOutputs(rig->outputs) > 0);
  CHECK(rig->nav.output().status == NavStatus::kTracking);
  CHECK(finalError(rig->nav.output(), sc) < 1.0);
  STRCMP_EQUAL("innovation-beyond-limit", irbnav::core::integrityFaultName(IntegrityFault::kInnovationBeyondLimit));
  STRCMP_EQUAL("lost", irbnav::core::navStatusName(NavStatus::kLost));
}

TEST(Integrity, TheChecksGiveEachReason) {
  irbnav::core::NavState<double> s;
  const irbnav::core::IntegrityLimits lim;
  CHECK(irbnav::core::checkNavState(s, lim) == IntegrityFault::kNone);
  s.v_n_mps.x() = 101.0;
  CHECK(irbnav::core::checkNavState(s, lim) == IntegrityFault::kSpeedBeyondLimit);
  s.v_n_mps.x() = std::numeric_limits<double>::quiet_NaN();
  CHECK(irbnav::core::checkNavState(s, lim) == IntegrityFault::kNonFinite);
  s = irbnav::core::NavState<double>{};
  s.p_n_m.y() = -2.5e5;
  CHECK(irbnav::core::checkNavState(s, lim) == IntegrityFault::kPositionOutOfBounds);
  s = irbnav::core::NavState<double>{};
  s.q_nb.coeffs() *= 1.1;
  CHECK(irbnav::core::checkNavState(s, lim) == IntegrityFault::kBadAttitude);
  Eigen::Matrix<float, 15, 15> p = Eigen::Matrix<float, 15, 15>::Identity();
  CHECK((irbnav::core::checkCovarianceDiagonal<float, 15>(p, lim)) == IntegrityFault::kNone);
  p(1, 1) = 2e8f;  // a 14 km position σ
  CHECK((irbnav::core::checkCovarianceDiagonal<float, 15>(p, lim)) == IntegrityFault::kCovarianceExploded);
  p(1, 1) = 1.0f;
  p(7, 7) = -1e-6f;
  CHECK((irbnav::core::checkCovarianceDiagonal<float, 15>(p, lim)) == IntegrityFault::kCovarianceNotPositive);
  p(7, 7) = std::numeric_limits<float>::infinity();
  CHECK((irbnav::core::checkCovarianceDiagonal<float, 15>(p, lim)) == IntegrityFault::kNonFinite);
}
