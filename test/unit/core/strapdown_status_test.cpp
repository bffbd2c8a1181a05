// What the strapdown does with samples it cannot integrate: each case returns its own status and
// leaves the state as documented in strapdown.hpp.
#include "irbnav/core/strapdown.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::NavState;
using irbnav::core::Strapdown;
using irbnav::hal::ImuKind;
using irbnav::hal::ImuSample;
using irbnav::hal::Status;

namespace {

ImuSample still(irbnav::hal::TimeUs t_us) {
  ImuSample s;
  s.t_meas_us = t_us;
  s.kind = ImuKind::kRate;
  s.f_b_mps2 = {0.0, 0.0, 9.80665};
  return s;
}

}  // namespace

TEST_GROUP(StrapdownStatus) {
  Strapdown<double> sd;
  void setup() override {
    // Not NavState{0, {}, {}, {}}: `{}` for an Eigen quaternion runs its default constructor, which leaves
    // the coefficients uninitialised. The member initialisers of NavState give identity and zeros.
    NavState<double> s0;
    s0.t_us = 0;
    sd.reset(s0);
  }
};

TEST(StrapdownStatus, FirstSampleAtTheStateTimePrimes) {
  CHECK(sd.step(still(0)) == Status::kPrimed);
  CHECK(sd.step(still(10'000)) == Status::kOk);
  CHECK_EQUAL(10'000, sd.state().t_us);
}

TEST(StrapdownStatus, UnknownStateTimeTakesTheFirstSample) {
  Strapdown<float> f;
  CHECK(f.step(still(123'456)) == Status::kPrimed);
  CHECK_EQUAL(123'456, f.state().t_us);
}

TEST(StrapdownStatus, TimeGoingBackwardsIsRejected) {
  sd.step(still(0));
  sd.step(still(10'000));
  CHECK(sd.step(still(5'000)) == Status::kTimeNotIncreasing);
  CHECK_EQUAL(10'000, sd.state().t_us);
}

TEST(StrapdownStatus, NaNAndInfinityAreRejected) {
  sd.step(still(0));
  ImuSample bad = still(10'000);
  bad.omega_b_radps[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK(sd.step(bad) == Status::kInvalidSample);
  bad = still(10'000);
  bad.f_b_mps2[2] = std::numeric_limits<double>::infinity();
  CHECK(sd.step(bad) == Status::kInvalidSample);
  CHECK_EQUAL(0, sd.state().t_us);
  CHECK(sd.state().p_n_m.allFinite());
}

TEST(StrapdownStatus, IncrementWithoutIntervalIsRejected) {
  ImuSample s;
  s.kind = ImuKind::kIncrement;
  s.t_meas_us = 10'000;
  s.dt_us = 0;
  CHECK(sd.step(s) == Status::kInvalidSample);
}

TEST(StrapdownStatus, GapIsNotIntegratedAcross) {
  sd.step(still(0));
  ImuSample moving = still(500'000);  // 0.5 s later, beyond the default 0.2 s
  moving.f_b_mps2 = {100.0, 0.0, 9.80665};
  CHECK(sd.step(moving) == Status::kGap);
  CHECK_EQUAL(500'000, sd.state().t_us);            // time moves on
  DOUBLES_EQUAL(0.0, sd.state().v_n_mps.norm(), 0.0);  // the state is held
  CHECK(sd.step(still(510'000)) == Status::kOk);    // and integration resumes from the new sample
}

TEST(StrapdownStatus, AcrossAGapThePositionCoastsAtTheLastVelocityThenHolds) {
  NavState<double> s0;
  s0.t_us = 0;
  s0.v_n_mps = {1.2, -0.5, 0.0};  // walking
  sd.reset(s0);
  sd.step(still(0));
  CHECK(sd.step(still(10'000)) == Status::kOk);
  const NavState<double> before = sd.state();
  CHECK(sd.step(still(510'000)) == Status::kGap);  // a 0.5 s unplug
  CHECK_EQUAL(510'000, sd.state().t_us);
  CHECK((sd.state().p_n_m - (before.p_n_m + before.v_n_mps * 0.5)).norm() < 1e-12);  // coasted
  CHECK((sd.state().v_n_mps - before.v_n_mps).norm() < 1e-12);                      // velocity held
  CHECK(sd.state().q_nb.isApprox(before.q_nb));                                       // attitude held
  // A gap longer than max_coast_us (2 s): coasts 2 s, holds the rest.
  const NavState<double> before_long = sd.state();
  CHECK(sd.step(still(10'510'000)) == Status::kGap);
  CHECK((sd.state().p_n_m - (before_long.p_n_m + before_long.v_n_mps * 2.0)).norm() < 1e-12);
  CHECK(sd.step(still(10'520'000)) == Status::kOk);  // integration resumes
}

TEST(StrapdownStatus, AFixTimeInsideAGapIsReachedByCoasting) {
  NavState<double> s0;
  s0.t_us = 0;
  s0.v_n_mps = {1.0, 0.0, 0.0};
  sd.reset(s0);
  sd.step(still(0));
  CHECK(sd.stepTo(still(600'000), 250'000) == Status::kGap);  // stop inside the gap, at a fix's capture time
  CHECK_EQUAL(250'000, sd.state().t_us);
  DOUBLES_EQUAL(0.25, sd.state().p_n_m.x(), 1e-12);
  CHECK(sd.step(still(600'000)) == Status::kGap);  // the rest of the gap
  DOUBLES_EQUAL(0.6, sd.state().p_n_m.x(), 1e-12);
}

TEST(StrapdownStatus, WithNoCoastingAGapIsHeld) {
  irbnav::core::StrapdownConfig c;
  c.max_coast_us = 0;
  Strapdown<float> f(c);
  NavState<float> s0;
  s0.t_us = 0;
  s0.v_n_mps = {1.0F, 0.0F, 0.0F};
  f.reset(s0);
  f.step(still(0));
  CHECK(f.step(still(500'000)) == Status::kGap);
  DOUBLES_EQUAL(0.0, f.state().p_n_m.x(), 0.0);
}

TEST(StrapdownStatus, StepToOutsideTheIntervalIsRejected) {
  sd.step(still(0));
  CHECK(sd.stepTo(still(10'000), 20'000) == Status::kTimeNotIncreasing);
  CHECK(sd.stepTo(still(10'000), 0) == Status::kOk);  // no-op at the state's time
  CHECK(sd.stepTo(still(10'000), 4'000) == Status::kOk);
  CHECK_EQUAL(4'000, sd.state().t_us);
}

TEST(StrapdownStatus, StatusNamesArePrintable) {
  STRCMP_EQUAL("gap", irbnav::hal::statusName(Status::kGap));
  STRCMP_EQUAL("time-not-increasing", irbnav::hal::statusName(Status::kTimeNotIncreasing));
}
