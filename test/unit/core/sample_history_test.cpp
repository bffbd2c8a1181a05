#include "irbnav/core/sample_history.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::ImuRecord;
using irbnav::core::SampleHistory;

namespace {
ImuRecord<double> rec(irbnav::hal::TimeUs t) {
  ImuRecord<double> r;
  r.t_meas_us = t;
  r.gyro = {0.1, 0.2, static_cast<double>(t)};
  return r;
}
}  // namespace

TEST_GROUP(SampleHistory){};

TEST(SampleHistory, KeepsOrderAndOverwritesTheOldestWhenFull) {
  SampleHistory<double, 16> h;
  for (int i = 1; i <= 20; ++i) h.push(rec(i * 10));
  CHECK_EQUAL(16u, h.size());
  CHECK_EQUAL(4u, h.overwritten());
  CHECK_EQUAL(50, h.oldestTimeUs());
  CHECK_EQUAL(200, h.newestTimeUs());
  for (std::size_t i = 0; i < h.size(); ++i) CHECK_EQUAL(static_cast<irbnav::hal::TimeUs>(50 + 10 * i), h.at(i).t_meas_us);
}

TEST(SampleHistory, UpperBoundFindsTheFirstLaterRecord) {
  SampleHistory<double, 16> h;
  for (int i = 1; i <= 20; ++i) h.push(rec(i * 10));
  CHECK_EQUAL(0u, h.upperBound(10));
  CHECK_EQUAL(1u, h.upperBound(50));
  CHECK_EQUAL(1u, h.upperBound(55));
  CHECK_EQUAL(16u, h.upperBound(200));
}

TEST(SampleHistory, RecordsRoundTripSamplesExactly) {
  irbnav::hal::ImuSample s;
  s.t_meas_us = 123;
  s.kind = irbnav::hal::ImuKind::kIncrement;
  s.dt_us = 10'000;
  s.dtheta_b_rad = {1e-3, -2e-3, 3.3e-3};
  s.dv_b_mps = {0.1, 0.2, 0.098};
  const irbnav::hal::ImuSample back = ImuRecord<double>::fromSample(s).toSample();
  CHECK(back.dtheta_b_rad == s.dtheta_b_rad);
  CHECK(back.dv_b_mps == s.dv_b_mps);
  CHECK_EQUAL(s.dt_us, back.dt_us);
  // In float, the conversion happens once: record → sample → record is the identity.
  const ImuRecord<float> f = ImuRecord<float>::fromSample(s);
  const ImuRecord<float> f2 = ImuRecord<float>::fromSample(f.toSample());
  CHECK(f.gyro == f2.gyro);
  CHECK(f.accel == f2.accel);
}

TEST(SampleHistory, CapacityFormula) {
  // 100 Hz, 1 s fixes, 2 s latency, 0.5 s margin: 100 × (2 + 2 + 0.5) = 450.
  CHECK_EQUAL(450u, irbnav::core::historyCapacityFor(100.0, 1.0, 2.0, 0.5));
  CHECK_EQUAL(15'001u, irbnav::core::historyCapacityFor(1000.0, 5.0, 5.0, 0.0001));
  CHECK_EQUAL(40u, sizeof(ImuRecord<float>));
  CHECK_EQUAL(64u, sizeof(ImuRecord<double>));
}
