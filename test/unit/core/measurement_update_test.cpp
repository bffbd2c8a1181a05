// The one gated Joseph-form update and the aiding sources' statistics: each form of H gives the textbook
// Kalman update computed densely, the gate and its lockout count by source, and the counters travel in
// the checkpoint.
#include "irbnav/core/measurement_update.hpp"

#include <cmath>

#include "irbnav/core/aid_sources.hpp"
#include "irbnav/core/error_state_filter.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::AidGate;
using irbnav::core::AidId;
using irbnav::core::AidStatus;
using irbnav::core::BlockMeasurement;
using irbnav::core::ErrorStateFilter;
using irbnav::core::FilterSnapshot;
using irbnav::core::fuseMeasurement;
using irbnav::core::Mat15;
using irbnav::core::RowMeasurement;
using irbnav::core::UpdateOutcome;
using irbnav::core::Vec15;

namespace {

/// A symmetric positive definite covariance with correlations everywhere.
Mat15<double> someCovariance() {
  Mat15<double> a;
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < 15; ++j) a(i, j) = std::sin(1.0 + 3.0 * i + 7.0 * j) * 0.3;
  }
  return a * a.transpose() + Mat15<double>::Identity() * 0.05;
}

/// The dense textbook update for H (m × 15) and R = σ² I: the reference the kernel must match.
template <int M>
void denseUpdate(Mat15<double>& p, const Eigen::Matrix<double, M, 15>& h, const Eigen::Matrix<double, M, 1>& r,
                 double sigma, Vec15<double>& dx) {
  const Eigen::Matrix<double, M, M> rr = Eigen::Matrix<double, M, M>::Identity() * sigma * sigma;
  const Eigen::Matrix<double, M, M> s = h * p * h.transpose() + rr;
  const Eigen::Matrix<double, 15, M> k = p * h.transpose() * s.inverse();
  dx = k * r;
  const Mat15<double> ikh = Mat15<double>::Identity() - k * h;
  p = ikh * p * ikh.transpose() + k * rr * k.transpose();
}

}  // namespace

TEST_GROUP(MeasurementUpdate){};

TEST(MeasurementUpdate, ABlockMeasurementIsTheDenseKalmanUpdate) {
  Mat15<double> p = someCovariance();
  Mat15<double> q = p;
  BlockMeasurement<double> m{6, Eigen::Vector3d(0.02, -0.01, 0.03), 0.01};
  AidStatus st;
  Vec15<double> dx, dx_ref;
  CHECK(fuseMeasurement<double>(p, m, AidGate{}, st, dx).outcome == UpdateOutcome::kApplied);
  Eigen::Matrix<double, 3, 15> h = Eigen::Matrix<double, 3, 15>::Zero();
  h.block<3, 3>(0, 6).setIdentity();
  denseUpdate<3>(q, h, m.r, m.sigma, dx_ref);
  CHECK((dx - dx_ref).norm() < 1e-12 * dx_ref.norm());
  CHECK((p - q).norm() < 1e-10 * q.norm());
  CHECK(st.fused == 1 && st.gated == 0);
}

TEST(MeasurementUpdate, ARowMeasurementIsTheDenseKalmanUpdate) {
  Mat15<double> p = someCovariance();
  Mat15<double> q = p;
  RowMeasurement<double> m;
  m.h(3) = 0.6;
  m.h(4) = 0.8;
  m.r = 0.25;
  m.sigma = 0.2;
  AidStatus st;
  Vec15<double> dx, dx_ref;
  CHECK(fuseMeasurement<double>(p, m, AidGate{}, st, dx).outcome == UpdateOutcome::kApplied);
  denseUpdate<1>(q, m.h, Eigen::Matrix<double, 1, 1>(m.r), m.sigma, dx_ref);
  CHECK((dx - dx_ref).norm() < 1e-12 * dx_ref.norm());
  CHECK((p - q).norm() < 1e-10 * q.norm());
}

TEST(MeasurementUpdate, TheGateRefusesAndChangesNothingThenTheLockoutForces) {
  const Mat15<double> p0 = someCovariance();
  Mat15<double> p = p0;
  RowMeasurement<double> m;
  m.h(0) = 1.0;
  m.r = 50.0;  // far beyond 3σ of any term here
  m.sigma = 0.1;
  const AidGate gate{9.0, 0.0, 2};
  AidStatus st;
  Vec15<double> dx = Vec15<double>::Zero();
  for (int i = 0; i < 2; ++i) {
    const auto r = fuseMeasurement<double>(p, m, gate, st, dx);
    CHECK(r.outcome == UpdateOutcome::kGated);
    CHECK(r.mahalanobis2 > 9.0);
    CHECK(p == p0);
    CHECK(dx.isZero());
  }
  CHECK_EQUAL(2, st.gated_in_a_row);
  CHECK(fuseMeasurement<double>(p, m, gate, st, dx).outcome == UpdateOutcome::kForced);
  CHECK(p != p0);
  CHECK_EQUAL(0, st.gated_in_a_row);
  CHECK_EQUAL(2u, st.gated);
  CHECK_EQUAL(1u, st.forced);
  CHECK_EQUAL(1u, st.fused);
  CHECK(st.test_ratio > 1.0f);
}

TEST(MeasurementUpdate, AnInnovationCovarianceNotPositiveIsInvalidAndChangesNothing) {
  Mat15<double> p = Mat15<double>::Zero();
  BlockMeasurement<double> m{0, Eigen::Vector3d(1.0, 0.0, 0.0), 0.0};
  AidStatus st;
  Vec15<double> dx;
  CHECK(fuseMeasurement<double>(p, m, AidGate{}, st, dx).outcome == UpdateOutcome::kInvalid);
  CHECK(p.isZero());
  CHECK_EQUAL(0u, st.fused);
}

TEST(MeasurementUpdate, TheFiltersSourcesCountAndTheirCountsAreInTheCheckpoint) {
  ErrorStateFilter<double> f;
  irbnav::hal::AbsoluteFix fix;
  fix.t_meas_us = 0;
  fix.has_attitude = true;
  fix.q_nb = {1.0, 0.0, 0.0, 0.0};
  fix.sigma_pos_m = 0.3;
  fix.sigma_att_rad = 0.02;
  CHECK(f.initialise(fix) == irbnav::hal::Status::kOk);
  CHECK(f.updatePosition(Eigen::Vector3d(0.1, 0.0, 0.0), 0.3).outcome == UpdateOutcome::kApplied);
  CHECK(f.updatePosition(Eigen::Vector3d(40.0, 0.0, 0.0), 0.3).outcome == UpdateOutcome::kGated);
  CHECK(f.updateAttitude(Eigen::Quaterniond(1.0, 0.001, 0.0, 0.0), 0.02).outcome == UpdateOutcome::kApplied);
  CHECK_EQUAL(1u, f.aidStatus(AidId::kPositionFix).fused);
  CHECK_EQUAL(1u, f.aidStatus(AidId::kPositionFix).gated);
  CHECK_EQUAL(1u, f.aidStatus(AidId::kAttitudeFix).fused);
  CHECK_EQUAL(0u, f.aidStatus(AidId::kLevelWalking).fused);
  FilterSnapshot<double> snap;
  f.save(snap);
  ErrorStateFilter<double> g;
  g.restore(snap);
  CHECK_EQUAL(1u, g.aidStatus(AidId::kPositionFix).gated);
  CHECK_EQUAL(1, g.aidStatus(AidId::kPositionFix).gated_in_a_row);
  STRCMP_EQUAL("walking-speed", irbnav::core::aidName(AidId::kWalkingSpeed));
}

TEST(MeasurementUpdate, HuberWeighsAFarMeasurementDownAsTheDenseUpdateWithRInflated) {
  const Mat15<double> p0 = someCovariance();
  BlockMeasurement<double> m{0, Eigen::Vector3d(6.0, -4.0, 2.0), 0.3};
  AidStatus st;
  Vec15<double> dx_full, dx_huber, dx_ref;
  Mat15<double> p_full = p0, p_huber = p0, q = p0;
  fuseMeasurement<double>(p_full, m, AidGate{}, st, dx_full);
  const AidGate huber{0.0, 0.0, 0, false, 2.0};
  CHECK(fuseMeasurement<double>(p_huber, m, huber, st, dx_huber).outcome == UpdateOutcome::kApplied);
  // The weight the kernel applies: d_S² against S = P_pp + σ² I, w = k √3 / d_S.
  const Eigen::Matrix3d s = p0.block<3, 3>(0, 0) + Eigen::Matrix3d::Identity() * (m.sigma * m.sigma);
  const double d2 = m.r.dot(s.inverse() * m.r);
  CHECK(d2 > 12.0);  // beyond 2 √3 σ: weighed down
  const double sigma_w = std::sqrt(m.sigma * m.sigma * std::sqrt(d2 / 12.0));
  Eigen::Matrix<double, 3, 15> h = Eigen::Matrix<double, 3, 15>::Zero();
  h.block<3, 3>(0, 0).setIdentity();
  denseUpdate<3>(q, h, m.r, sigma_w, dx_ref);
  CHECK((dx_huber - dx_ref).norm() < 1e-10 * dx_ref.norm());
  CHECK((p_huber - q).norm() < 1e-9 * q.norm());
  CHECK(dx_huber.head<3>().norm() < dx_full.head<3>().norm());
  // A measurement within 2 √3 σ is fused in full.
  BlockMeasurement<double> near{0, Eigen::Vector3d(0.05, 0.02, 0.0), 0.3};
  Mat15<double> p_a = p0, p_b = p0;
  Vec15<double> dx_a, dx_b;
  fuseMeasurement<double>(p_a, near, AidGate{}, st, dx_a);
  fuseMeasurement<double>(p_b, near, huber, st, dx_b);
  CHECK(dx_a == dx_b);
  CHECK(p_a == p_b);
}
