// The fix queue: every validation class counted, FIFO order, capacity, and a real two-thread run.
#include "irbnav/core/fix_queue.hpp"

#include <thread>

#include "test_fixes.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::FixQueue;
using irbnav::core::FixVerdict;
using irbnav::hal::AbsoluteFix;

namespace {

AbsoluteFix goodFix(irbnav::hal::TimeUs t_capture_us, irbnav::hal::DurationUs latency_us = 1'000'000) {
  return irbnav::test::plausibleFix(t_capture_us, latency_us);
}

}  // namespace

TEST_GROUP(FixQueue) {
  FixQueue<4> q;
  void setup() override { q.setHorizon(5'000'000); }
};

TEST(FixQueue, AcceptsAndKeepsArrivalOrder) {
  CHECK(q.push(goodFix(3'000'000)) == FixVerdict::kAccepted);
  CHECK(q.push(goodFix(1'000'000)) == FixVerdict::kAccepted);  // out of capture order: kept as arrived
  AbsoluteFix out;
  CHECK(q.peek(out));
  CHECK_EQUAL(3'000'000, out.t_meas_us);
  CHECK(q.pop(out));
  CHECK(q.pop(out));
  CHECK_EQUAL(1'000'000, out.t_meas_us);
  CHECK(!q.pop(out));
  CHECK_EQUAL(2u, q.count(FixVerdict::kAccepted));
}

TEST(FixQueue, NonFiniteFieldsAreRejected) {
  AbsoluteFix f = goodFix(1'000'000);
  f.p_n_m[1] = std::numeric_limits<double>::quiet_NaN();
  CHECK(q.push(f) == FixVerdict::kNonFinite);
  f = goodFix(1'000'000);
  f.q_nb[2] = std::numeric_limits<double>::infinity();
  CHECK(q.push(f) == FixVerdict::kNonFinite);
  f = goodFix(1'000'000);
  f.sigma_pos_m = std::numeric_limits<double>::quiet_NaN();
  CHECK(q.push(f) == FixVerdict::kNonFinite);
  f = goodFix(1'000'000);
  f.has_attitude = false;  // an unused quaternion is not looked at
  f.q_nb[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK(q.push(f) == FixVerdict::kAccepted);
  CHECK_EQUAL(3u, q.count(FixVerdict::kNonFinite));
}

TEST(FixQueue, QuaternionsAreRenormalisedOrRejected) {
  AbsoluteFix f = goodFix(1'000'000);
  f.q_nb = {0.7, 0.0, 0.0, 0.715};  // |q| = 1.0006: renormalised
  CHECK(q.push(f) == FixVerdict::kAccepted);
  CHECK_EQUAL(1u, q.renormalised());
  AbsoluteFix out;
  q.pop(out);
  const double n = std::sqrt(out.q_nb[0] * out.q_nb[0] + out.q_nb[3] * out.q_nb[3]);
  DOUBLES_EQUAL(1.0, n, 1e-15);
  f = goodFix(2'000'000);
  f.q_nb = {0.5, 0.5, 0.0, 0.0};  // |q| = 0.707: rejected
  CHECK(q.push(f) == FixVerdict::kBadQuaternion);
}

TEST(FixQueue, ImplausibleFixesAreRejectedByReason) {
  AbsoluteFix f = goodFix(1'000'000);
  f.p_n_m[0] = 1e300;
  CHECK(q.push(f) == FixVerdict::kOutsideArea);
  f = goodFix(1'000'000);
  f.sigma_pos_m = 1e160;
  CHECK(q.push(f) == FixVerdict::kSigmaOutOfRange);
  f = goodFix(1'000'000);
  f.t_meas_us = INT64_MIN + 1;  // the latency would overflow
  CHECK(q.push(f) == FixVerdict::kTimeOutOfRange);
  irbnav::hal::FixLimits small;
  small.max_position_m = 1.0;  // a working area of its own
  q.setLimits(small);
  CHECK(q.push(goodFix(1'000'000)) == FixVerdict::kOutsideArea);
  CHECK_EQUAL(2u, q.count(FixVerdict::kOutsideArea));
  CHECK_EQUAL(1u, q.count(FixVerdict::kSigmaOutOfRange));
  CHECK_EQUAL(1u, q.count(FixVerdict::kTimeOutOfRange));
  CHECK_EQUAL(0u, q.count(FixVerdict::kAccepted));
  CHECK_EQUAL(4u, q.rejected());
  STRCMP_EQUAL("outside-area", irbnav::core::fixVerdictName(FixVerdict::kOutsideArea));
}

TEST(FixQueue, CaptureAfterArrivalIsRejected) {
  AbsoluteFix f = goodFix(2'000'000);
  f.t_rx_us = 1'999'999;
  CHECK(q.push(f) == FixVerdict::kCaptureAfterArrival);
}

TEST(FixQueue, LatencyBeyondTheHorizonIsTooOldNeverClamped) {
  CHECK(q.push(goodFix(1'000'000, 5'000'000)) == FixVerdict::kAccepted);  // exactly at the horizon
  CHECK(q.push(goodFix(2'000'000, 5'000'001)) == FixVerdict::kTooOld);
  CHECK_EQUAL(1u, q.count(FixVerdict::kTooOld));
  CHECK_EQUAL(1u, q.size());
}

TEST(FixQueue, DuplicateCaptureTimesAreRejected) {
  CHECK(q.push(goodFix(1'000'000)) == FixVerdict::kAccepted);
  AbsoluteFix out;
  q.pop(out);  // even after it left the queue
  CHECK(q.push(goodFix(1'000'000, 1'500'000)) == FixVerdict::kDuplicate);
}

TEST(FixQueue, FullQueueIsCountedAndKeepsWhatItHas) {
  for (int i = 0; i < 4; ++i) CHECK(q.push(goodFix(1'000'000 * (i + 1))) == FixVerdict::kAccepted);
  CHECK(q.push(goodFix(9'000'000)) == FixVerdict::kQueueFull);
  CHECK_EQUAL(4u, q.size());
  CHECK_EQUAL(4u, q.capacity());
  CHECK_EQUAL(1u, q.rejected());
  AbsoluteFix out;
  q.pop(out);
  CHECK_EQUAL(1'000'000, out.t_meas_us);
  CHECK(q.push(goodFix(9'000'000)) == FixVerdict::kAccepted);  // room again
}

TEST(FixQueue, VerdictNamesArePrintable) {
  STRCMP_EQUAL("too-old", irbnav::core::fixVerdictName(FixVerdict::kTooOld));
  STRCMP_EQUAL("queue-full", irbnav::core::fixVerdictName(FixVerdict::kQueueFull));
}

TEST(FixQueue, OneProducerThreadOneConsumerThread) {
  // 20,000 fixes through a queue of 4 between two threads: every accepted fix arrives once, in order.
  static FixQueue<4> shared;
  shared.setHorizon(INT64_MAX);
  constexpr int kN = 20'000;
  std::thread producer([] {
    for (int i = 1; i <= kN; ++i) {
      while (shared.push(goodFix(i, 0)) == FixVerdict::kQueueFull) std::this_thread::yield();
    }
  });
  int received = 0;
  irbnav::hal::TimeUs last = 0;
  bool in_order = true;
  while (received < kN) {
    AbsoluteFix f;
    if (shared.pop(f)) {
      in_order = in_order && f.t_meas_us == last + 1;
      last = f.t_meas_us;
      ++received;
    } else {
      std::this_thread::yield();
    }
  }
  producer.join();
  CHECK(in_order);
  CHECK_EQUAL(static_cast<std::uint32_t>(kN), shared.count(FixVerdict::kAccepted));
  CHECK_EQUAL(0u, shared.size());
}
