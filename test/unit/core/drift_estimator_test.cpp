// The drift from two attitude fixes, solved exactly (method-notes.md: the commuting closed form fails on
// handheld motion). A tumbling motion makes the difference visible.
#include "irbnav/core/drift_estimator.hpp"

#include "irbnav/core/so3.hpp"
#include "irbnav/core/synthetic_motion.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::Harmonic;
using irbnav::core::SampleHistory;
using irbnav::core::SyntheticImu;
using irbnav::core::SyntheticMotion;

namespace {

SyntheticMotion tumbling() {
  const Harmonic p[3] = {{}, {}, {}};
  const Harmonic e[3] = {{0.0, 0.3, 0.0, 1.5, 2.0, 0.0},    // yaw: ±1.5 rad at 2 rad/s
                         {0.0, 0.0, 0.0, 0.8, 2.7, 0.4},    // pitch: ±0.8 rad
                         {0.0, 0.0, 0.0, 1.2, 3.1, 1.0}};   // roll: ±1.2 rad: rates of several rad/s
  return SyntheticMotion(p, e);
}

template <typename S>
struct DriftCase {
  SampleHistory<S, 1024> history;
  Eigen::Quaterniond q0;
  Eigen::Quaterniond q1;
  irbnav::hal::TimeUs t0 = 1'000'000;
  irbnav::hal::TimeUs t1 = 3'000'000;

  DriftCase(const SyntheticMotion& m, const Eigen::Vector3d& drift, irbnav::hal::ImuKind kind) {
    const SyntheticImu imu(m, 10'000, kind, 9.80665);
    for (std::int64_t k = kind == irbnav::hal::ImuKind::kRate ? 0 : 1; k <= 400; ++k) {
      irbnav::hal::ImuSample s = imu.sample(k);
      for (unsigned i = 0; i < 3; ++i) {
        if (kind == irbnav::hal::ImuKind::kRate) s.omega_b_radps[i] += drift[i];
        else s.dtheta_b_rad[i] += drift[i] * 0.01;
      }
      history.push(irbnav::core::ImuRecord<S>::fromSample(s));
    }
    q0 = m.at(1.0, 9.80665).q_nb;
    q1 = m.at(3.0, 9.80665).q_nb;
  }
};

}  // namespace

TEST_GROUP(DriftEstimator){};

TEST(DriftEstimator, RecoversTheDriftOnTumblingMotion) {
  const Eigen::Vector3d drift(0.02, -0.05, 0.03);
  for (irbnav::hal::ImuKind kind : {irbnav::hal::ImuKind::kRate, irbnav::hal::ImuKind::kIncrement}) {
    DriftCase<double> c(tumbling(), drift, kind);
    const auto sol = irbnav::core::solveDrift<double>(c.history, irbnav::core::StrapdownConfig{}, c.t0, c.q0, c.t1,
                                                      c.q1, Eigen::Vector3d::Zero());
    CHECK(sol.converged);
    CHECK(sol.iterations <= 6);
    CHECK(sol.residual_rad < 1e-12);
    // What remains is the strapdown's own integration error over 2 s of tumbling, divided by 2 s.
    const double err = (sol.drift_b_radps - drift).norm();
    if (std::getenv("IRBNAV_TEST_VERBOSE") != nullptr) {
      const Eigen::Vector3d approx =
          irbnav::core::commutingDriftApproximation<double>(c.history, c.t0, c.q0, c.t1, c.q1);
      std::printf("\n  %s: exact solve err %.3e rad/s in %d iterations; commuting closed form err %.3e rad/s",
                  kind == irbnav::hal::ImuKind::kRate ? "rates" : "increments", err, sol.iterations,
                  (approx - drift).norm());
    }
    CHECK(err < (kind == irbnav::hal::ImuKind::kRate ? 2e-3 : 1e-5));
  }
}

TEST(DriftEstimator, TheCommutingClosedFormVisiblyFailsThere) {
  const Eigen::Vector3d drift(0.02, -0.05, 0.03);
  DriftCase<double> c(tumbling(), drift, irbnav::hal::ImuKind::kRate);
  const Eigen::Vector3d approx = irbnav::core::commutingDriftApproximation<double>(c.history, c.t0, c.q0, c.t1, c.q1);
  CHECK((approx - drift).norm() > 0.05);
}

TEST(DriftEstimator, FloatConverges) {
  const Eigen::Vector3d drift(0.02, -0.05, 0.03);
  DriftCase<float> c(SyntheticMotion::handheldWalk(), drift, irbnav::hal::ImuKind::kIncrement);
  const auto sol = irbnav::core::solveDrift<float>(c.history, irbnav::core::StrapdownConfig{}, c.t0, c.q0.cast<float>(),
                                                   c.t1, c.q1.cast<float>(), Eigen::Vector3f::Zero());
  CHECK(sol.converged);
  CHECK((sol.drift_b_radps.cast<double>() - drift).norm() < 2e-5);
}

TEST(DriftEstimator, ZeroDriftStaysZero) {
  DriftCase<double> c(SyntheticMotion::handheldWalk(), Eigen::Vector3d::Zero(), irbnav::hal::ImuKind::kIncrement);
  const auto sol = irbnav::core::solveDrift<double>(c.history, irbnav::core::StrapdownConfig{}, c.t0, c.q0, c.t1, c.q1,
                                                    Eigen::Vector3d::Zero());
  CHECK(sol.converged);
  CHECK(sol.drift_b_radps.norm() < 1e-7);
}
